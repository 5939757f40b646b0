// Who is calling: bearer tokens from pendulard --tokens FILE (one "TOKEN USER ROLE" per line, role
// user or admin), checked for every call on a TLS port by a gRPC AuthMetadataProcessor, and looked
// up again by the handlers that decide what a caller may see. Tokens are never logged.
#pragma once

#include <grpcpp/grpcpp.h>
#include <grpcpp/security/auth_metadata_processor.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace pendular::server {

struct Identity {
  std::string user;
  bool admin = false;
};

class TokenTable {
 public:
  // Reads FILE: its mode must give nothing to group or others (0600 or stricter), every line is
  // "TOKEN USER ROLE" (blank lines and # comments aside), tokens at least 16 characters and unique.
  // Throws std::invalid_argument with one line naming the file, the line and what is wrong.
  static std::shared_ptr<const TokenTable> load(const std::string& path);
  std::optional<Identity> find(const std::string& token) const;
  std::size_t size() const { return by_token_.size(); }

 private:
  std::map<std::string, Identity> by_token_;
};

// The caller of one RPC. `restricted` false: the daemon has no --tokens, every caller sees all
// (the loopback default). Otherwise `who` is the authenticated user.
struct Caller {
  bool restricted = false;
  Identity who;
  // May this caller see or change a job or campaign owned by `owner`?
  bool may_access(const std::string& owner) const {
    return !restricted || who.admin || (!who.user.empty() && owner == who.user);
  }
  // The owner recorded for what this caller submits.
  std::string owner() const { return restricted ? who.user : std::string(); }
};

// The bearer token of a call's metadata ("authorization: Bearer TOKEN"), empty when there is none.
std::string bearer_token(const std::multimap<grpc::string_ref, grpc::string_ref>& metadata);

// Refuses calls without a token (UNAUTHENTICATED "no token ...") or with one not in the table
// (UNAUTHENTICATED "token not recognised").
class TokenAuthProcessor final : public grpc::AuthMetadataProcessor {
 public:
  explicit TokenAuthProcessor(std::shared_ptr<const TokenTable> tokens) : tokens_(std::move(tokens)) {}
  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context, OutputMetadata* consumed,
                       OutputMetadata* response) override;

 private:
  std::shared_ptr<const TokenTable> tokens_;
};

// Who calls, from the call's metadata and the daemon's table (null table: no --tokens, unrestricted).
// A call with no or an unknown token on a restricted daemon never reaches a handler (the processor
// refused it); here it yields a restricted caller with no user, who may see nothing.
Caller caller_of(const grpc::ServerContextBase& ctx, const TokenTable* tokens);

// True for a host part of --listen that only this machine reaches: 127.0.0.0/8, ::1, localhost.
bool is_loopback_host(const std::string& host);

}  // namespace pendular::server

#include "auth.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pendular::server {

namespace {
constexpr std::size_t kMinTokenBytes = 16;
}

std::shared_ptr<const TokenTable> TokenTable::load(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::invalid_argument("--tokens " + path + " cannot be read: " + std::strerror(errno));
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::invalid_argument("--tokens " + path + " has mode " + mode +
                                ", readable by others; it must be 0600 or stricter (chmod 600 " + path + ")");
  }
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--tokens " + path + " cannot be read: " + std::strerror(errno));
  auto table = std::make_shared<TokenTable>();
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string token, user, role, extra;
    if (!(words >> token)) continue;
    const std::string where = "--tokens " + path + " line " + std::to_string(n);
    if (!(words >> user >> role) || (words >> extra))
      throw std::invalid_argument(where + ": must be TOKEN USER ROLE (three words)");
    if (role != "user" && role != "admin")
      throw std::invalid_argument(where + ": role must be user or admin, got '" + role + "'");
    if (token.size() < kMinTokenBytes)
      throw std::invalid_argument(where + ": the token must be at least " + std::to_string(kMinTokenBytes) +
                                  " characters (e.g. openssl rand -hex 24)");
    if (!table->by_token_.emplace(token, Identity{user, role == "admin"}).second)
      throw std::invalid_argument(where + ": the token of user " + user + " is already given to another line");
  }
  if (table->by_token_.empty()) throw std::invalid_argument("--tokens " + path + " holds no token");
  return table;
}

std::optional<Identity> TokenTable::find(const std::string& token) const {
  auto it = by_token_.find(token);
  if (it == by_token_.end()) return std::nullopt;
  return it->second;
}

std::string bearer_token(const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) {
  auto it = metadata.find("authorization");
  if (it == metadata.end()) return {};
  const std::string value(it->second.data(), it->second.size());
  constexpr const char* kBearer = "Bearer ";
  if (value.rfind(kBearer, 0) != 0) return {};
  return value.substr(std::strlen(kBearer));
}

grpc::Status TokenAuthProcessor::Process(const InputMetadata& auth_metadata, grpc::AuthContext*, OutputMetadata*,
                                         OutputMetadata*) {
  const std::string token = bearer_token(auth_metadata);
  if (token.empty())
    return {grpc::StatusCode::UNAUTHENTICATED,
            "no token: this pendulard needs one (pendular --token TOKEN, or $PENDULAR_TOKEN)"};
  if (!tokens_->find(token))
    return {grpc::StatusCode::UNAUTHENTICATED, "token not recognised by this pendulard (check --token / $PENDULAR_TOKEN)"};
  return grpc::Status::OK;
}

Caller caller_of(const grpc::ServerContextBase& ctx, const TokenTable* tokens) {
  Caller c;
  if (!tokens) return c;
  c.restricted = true;
  if (auto id = tokens->find(bearer_token(ctx.client_metadata()))) c.who = *id;
  return c;
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "[::1]" || host == "::1" || host == "ip6-localhost") return true;
  // 127.0.0.0/8 in dotted quad.
  if (host.rfind("127.", 0) != 0) return false;
  int parts = 0;
  std::size_t i = 0;
  while (i <= host.size()) {
    const std::size_t dot = host.find('.', i);
    const std::string p = host.substr(i, dot == std::string::npos ? std::string::npos : dot - i);
    if (p.empty() || p.size() > 3 || p.find_first_not_of("0123456789") != std::string::npos || std::stoi(p) > 255)
      return false;
    ++parts;
    if (dot == std::string::npos) break;
    i = dot + 1;
  }
  return parts == 4;
}

}  // namespace pendular::server

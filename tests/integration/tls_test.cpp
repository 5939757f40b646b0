// Remote submission secured: TLS with a throwaway CA (openssl), bearer tokens with owners. A
// plaintext client cannot talk to a TLS port; no token or a wrong one exits 4; user B neither
// reads nor cancels user A's job while an admin can; a listen beyond loopback without TLS and
// tokens is refused at start.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::pendulard_path;
using pendular::testing::run;
using pendular::testing::RunResult;

const std::string kAlice = "alice-token-0123456789abcdef";
const std::string kBob = "bob-token-0123456789abcdef";
const std::string kRoot = "root-token-0123456789abcdef";

// A CA and a server certificate for 127.0.0.1 / localhost, made once for the whole binary.
class Pki {
 public:
  static const Pki& get() {
    static Pki p;
    return p;
  }
  ~Pki() { std::filesystem::remove_all(dir); }
  std::string dir, ca, cert, key, tokens, other_ca;
  std::string client_cert() const { return dir + "/client.pem"; }
  std::string client_key() const { return dir + "/client.key"; }
  std::string rogue_cert() const { return dir + "/rogue.pem"; }
  std::string rogue_key() const { return dir + "/rogue.key"; }

 private:
  Pki() {
    char tmpl[] = "/tmp/pendular-tls-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp");
    dir = tmpl;
    ca = dir + "/ca.pem";
    cert = dir + "/server.pem";
    key = dir + "/server.key";
    tokens = dir + "/tokens";
    other_ca = dir + "/other-ca.pem";
    const std::string script =
        "set -e; cd " + dir + "; "
        "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=pendular-test-ca -keyout ca.key -out ca.pem "
        "2>/dev/null; "
        "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=other-ca -keyout other.key -out other-ca.pem "
        "2>/dev/null; "
        "openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout server.key -out server.csr 2>/dev/null; "
        "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\n' > san.ext; "
        "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 -extfile san.ext "
        "-out server.pem 2>/dev/null; "
        // A client certificate from the same CA, and one from another, for --tls-client-ca.
        "openssl req -newkey rsa:2048 -nodes -subj /CN=alice -keyout client.key -out client.csr 2>/dev/null; "
        "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 -out client.pem 2>/dev/null; "
        "openssl req -newkey rsa:2048 -nodes -subj /CN=mallory -keyout rogue.key -out rogue.csr 2>/dev/null; "
        "openssl x509 -req -in rogue.csr -CA other-ca.pem -CAkey other.key -CAcreateserial -days 2 -out rogue.pem "
        "2>/dev/null";
    auto r = run({"/bin/sh", "-c", script});
    if (r.exit_code != 0) throw std::runtime_error("openssl failed: " + r.err);
    std::ofstream(tokens) << "# test tokens\n"
                          << kAlice << " alice user\n"
                          << kBob << " bob user\n"
                          << kRoot << " root admin\n";
    ::chmod(tokens.c_str(), 0600);
  }
};

std::vector<std::string> secure_args() {
  const Pki& p = Pki::get();
  return {"--tls-cert", p.cert, "--tls-key", p.key, "--tokens", p.tokens, "--workers", "1"};
}

RunResult cli(const Daemon& d, const std::string& token, std::vector<std::string> args) {
  std::vector<std::string> argv = {pendular_path(), "--server", d.address(), "--tls-ca", Pki::get().ca};
  if (!token.empty()) argv.insert(argv.end(), {"--token", token});
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv);
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string submit_as(const Daemon& d, const std::string& token) {
  auto r = cli(d, token, {"submit", "triaxial", "--particles", "2000", "--max-strain", "0.2"});  // runs for minutes
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto at = r.out.find("j-");
  return at == std::string::npos ? "" : r.out.substr(at, 14);
}

TEST(Tls, PlaintextToATlsPortFails) {
  Daemon d(secure_args());
  auto r = run({pendular_path(), "--server", d.address(), "--timeout", "5", "info"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  // A client that trusts another CA is refused the same way.
  auto other = run({pendular_path(), "--server", d.address(), "--timeout", "5", "--tls-ca", Pki::get().other_ca,
                    "--token", kAlice, "info"});
  EXPECT_NE(other.exit_code, 0);
  // With the CA and a token it works.
  auto ok = cli(d, kAlice, {"info"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(Tls, NoTokenOrAWrongOneExits4WithOneLine) {
  Daemon d(secure_args());
  auto none = cli(d, "", {"jobs"});
  EXPECT_EQ(none.exit_code, 4) << none.err;
  EXPECT_EQ(lines(none.err), 1) << none.err;
  EXPECT_NE(none.err.find("no token"), std::string::npos) << none.err;
  auto wrong = cli(d, "not-a-token-of-this-daemon", {"jobs"});
  EXPECT_EQ(wrong.exit_code, 4) << wrong.err;
  EXPECT_EQ(lines(wrong.err), 1) << wrong.err;
  EXPECT_NE(wrong.err.find("not recognised"), std::string::npos) << wrong.err;
  // Every service asks, not only the job queue.
  EXPECT_EQ(cli(d, "", {"info"}).exit_code, 4);
  EXPECT_EQ(cli(d, "", {"bridge", "solve", "--r", "1", "--theta", "0", "--ustar", "100", "--delta1", "10"}).exit_code, 4);
  // Tokens never reach the log.
  EXPECT_EQ(d.stderr_text().find("not-a-token"), std::string::npos);
  EXPECT_EQ(d.stderr_text().find(kAlice), std::string::npos);
}

TEST(Tls, UsersSeeAndCancelOnlyTheirOwnJobsAndAdminsAll) {
  Daemon d(secure_args());
  const std::string a = submit_as(d, kAlice);
  ASSERT_FALSE(a.empty());
  // Bob can neither read nor cancel nor watch alice's job, nor list her jobs.
  for (const std::vector<std::string>& cmd : {std::vector<std::string>{"status", a}, {"cancel", a}, {"results", a},
                                               {"watch", a}, {"jobs", "--owner", "alice"}}) {
    auto r = cli(d, kBob, cmd);
    EXPECT_EQ(r.exit_code, 4) << cmd[0] << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("permission denied"), std::string::npos) << r.err;
  }
  auto bob_jobs = cli(d, kBob, {"-o", "json", "jobs"});
  EXPECT_EQ(bob_jobs.exit_code, 0) << bob_jobs.err;
  EXPECT_EQ(bob_jobs.out.find(a), std::string::npos) << "bob's list holds only bob's jobs";
  EXPECT_EQ(cli(d, kBob, {"backup", Pki::get().dir + "/bob.db"}).exit_code, 4) << "a backup holds every user's jobs";
  // Alice sees her job with her name on it; the admin sees it and filters by owner.
  auto mine = cli(d, kAlice, {"-o", "json", "status", a});
  EXPECT_EQ(mine.exit_code, 0) << mine.err;
  EXPECT_NE(mine.out.find("\"owner\":\"alice\""), std::string::npos) << mine.out;
  auto admin = cli(d, kRoot, {"-o", "json", "jobs", "--owner", "alice"});
  EXPECT_EQ(admin.exit_code, 0) << admin.err;
  EXPECT_NE(admin.out.find(a), std::string::npos) << admin.out;
  EXPECT_EQ(cli(d, kRoot, {"-o", "json", "jobs", "--owner", "bob"}).out.find(a), std::string::npos);
  // The admin can cancel it.
  auto cancel = cli(d, kRoot, {"cancel", a});
  EXPECT_EQ(cancel.exit_code, 0) << cancel.err;
  const std::string b = submit_as(d, kBob);
  auto own = cli(d, kBob, {"cancel", b});
  EXPECT_EQ(own.exit_code, 0) << "bob cancels his own: " << own.err;
}

TEST(Tls, TheEnvironmentCarriesCaAndToken) {
  Daemon d(secure_args());
  auto r = run({pendular_path(), "--server", d.address(), "-o", "json", "jobs"},
               {"PENDULAR_TLS_CA=" + Pki::get().ca, "PENDULAR_TOKEN=" + kAlice});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  auto bad = run({pendular_path(), "--server", d.address(), "jobs"},
                 {"PENDULAR_TLS_CA=" + Pki::get().ca, "PENDULAR_TOKEN=wrong-token-xxxxxxxxxxxx"});
  EXPECT_EQ(bad.exit_code, 4) << bad.err;
}

TEST(Tls, ATokenIsNeverSentInPlaintext) {
  Daemon d;  // loopback, no TLS: works as before, without tokens
  auto plain = run({pendular_path(), "--server", d.address(), "info"});
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  auto r = run({pendular_path(), "--server", d.address(), "--token", kAlice, "info"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--token needs --tls-ca"), std::string::npos) << r.err;
}

TEST(Tls, ClientCertificatesWhenTheDaemonAsksForThem) {
  const Pki& p = Pki::get();
  auto args = secure_args();
  args.insert(args.end(), {"--tls-client-ca", p.ca});
  Daemon d(args);
  auto none = cli(d, kAlice, {"--timeout", "5", "info"});
  EXPECT_NE(none.exit_code, 0) << "no client certificate: " << none.out;
  auto rogue = cli(d, kAlice, {"--timeout", "5", "--tls-cert", p.rogue_cert(), "--tls-key", p.rogue_key(), "info"});
  EXPECT_NE(rogue.exit_code, 0) << "a certificate from another CA: " << rogue.out;
  auto ok = cli(d, kAlice, {"--tls-cert", p.client_cert(), "--tls-key", p.client_key(), "info"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  auto no_token = cli(d, "", {"--tls-cert", p.client_cert(), "--tls-key", p.client_key(), "info"});
  EXPECT_EQ(no_token.exit_code, 4) << "a certificate does not replace the token: " << no_token.err;
}

RunResult start(std::vector<std::string> args) {
  char tmpl[] = "/tmp/pendular-refuse-XXXXXX";
  if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp");
  std::vector<std::string> argv = {"/usr/bin/timeout", "20", pendulard_path(), "--data-dir", tmpl};
  argv.insert(argv.end(), args.begin(), args.end());
  auto r = run(argv);
  std::filesystem::remove_all(tmpl);
  return r;
}

TEST(Tls, BeyondLoopbackWithoutTlsAndTokensIsRefused) {
  const Pki& p = Pki::get();
  auto bare = start({"--listen", "0.0.0.0:0"});
  EXPECT_EQ(bare.exit_code, 2) << bare.err;
  EXPECT_EQ(lines(bare.err), 1) << bare.err;
  EXPECT_NE(bare.err.find("add --tls-cert FILE --tls-key FILE --tokens FILE"), std::string::npos) << bare.err;
  auto tls_only = start({"--listen", "[::]:0", "--tls-cert", p.cert, "--tls-key", p.key});
  EXPECT_EQ(tls_only.exit_code, 2) << tls_only.err;
  EXPECT_NE(tls_only.err.find("add --tokens FILE"), std::string::npos) << tls_only.err;
  auto tokens_no_tls = start({"--listen", "127.0.0.1:0", "--tokens", p.tokens});
  EXPECT_EQ(tokens_no_tls.exit_code, 2) << tokens_no_tls.err;
  EXPECT_NE(tokens_no_tls.err.find("--tokens needs --tls-cert"), std::string::npos) << tokens_no_tls.err;
  // A tokens file others can read is refused, naming the fix.
  const std::string loose = p.dir + "/loose-tokens";
  std::ofstream(loose) << kAlice << " alice user\n";
  ::chmod(loose.c_str(), 0644);
  auto r = start({"--listen", "127.0.0.1:0", "--tls-cert", p.cert, "--tls-key", p.key, "--tokens", loose});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("chmod 600"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(kAlice), std::string::npos) << "the token is not echoed";
}

}  // namespace

// SPDX-License-Identifier: Apache-2.0
// ldemctl against a daemon with bearer tokens and TLS: the token is sent from
// whichever place the settings give it (flag, LDEM_TOKEN, config file), a
// missing one is a clear error, and --ca-cert gets a TLS connection.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "client/ldemd_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using ldem::testing::Captured;
using ldem::testing::field;
using ldem::testing::lines_of;
using ldem::testing::parse_json;
using ldem::testing::run_shell;

class SecureConnection : public ldem::testing::RemoteCliTest {
 protected:
  void SetUp() override {
    RemoteCliTest::SetUp();
    tokens_ =
        write("tokens", "# token owner\nalice-token-5b7e31c0 alice\nbob-token-0d94aa17 bob\n");
    chmod(tokens_.c_str(), 0600);
    alice_ = write("alice.token", "alice-token-5b7e31c0\n");
    chmod(alice_.c_str(), 0600);
  }
  fs::path scenario() { return write("small_valid.textproto", small_scenario()); }

  fs::path tokens_, alice_;
};

TEST_F(SecureConnection, TheTokenComesFromTheFlagTheEnvironmentOrTheConfigFile) {
  start_daemon({"--tokens-file", tokens_.string()});
  const Captured none = ldemctl("list");
  EXPECT_EQ(none.exit_code, 1) << none.err;
  EXPECT_NE(none.err.find("wants a valid token"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("--token-file"), std::string::npos) << none.err;

  const Captured submitted =
      ldemctl("--token-file " + alice_.string() + " submit " + scenario().string() + " --watch");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const std::string job_id = lines_of(submitted.out).front();

  ::setenv("LDEM_TOKEN", "alice-token-5b7e31c0", 1);
  const Captured from_env = ldemctl("get -o json " + job_id);
  ::unsetenv("LDEM_TOKEN");
  ASSERT_EQ(from_env.exit_code, 0) << from_env.err;
  EXPECT_EQ(field(parse_json(from_env.out), "owner").string_value(), "alice");

  fs::create_directories(dir_ / "home" / ".config" / "ldem");
  std::ofstream(dir_ / "home" / ".config" / "ldem" / "config")
      << "token_file = " << alice_.string() << "\n";
  EXPECT_EQ(ldemctl("get " + job_id).exit_code, 0);

  // Another owner's job does not exist for bob; a wrong token is refused.
  EXPECT_EQ(ldemctl("--token bob-token-0d94aa17 get " + job_id).exit_code, 7);
  EXPECT_EQ(ldemctl("--token wrong get " + job_id).exit_code, 1);
}

TEST_F(SecureConnection, CaCertGivesATlsConnection) {
  const fs::path cert = dir_ / "cert.pem", key = dir_ / "key.pem";
  ASSERT_EQ(run_shell("openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
                      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
                          key.string() + " -out " + cert.string(),
                      dir_)
                .exit_code,
            0);
  start_daemon(
      {"--tls-cert", cert.string(), "--tls-key", key.string(), "--tokens-file", tokens_.string()});
  const std::string auth = "--token-file " + alice_.string() + " ";
  const Captured tls = ldemctl(auth + "--ca-cert " + cert.string() + " submit -w " +
                               scenario().string() + " --fetch " + (dir_ / "out/").string());
  EXPECT_EQ(tls.exit_code, 0) << tls.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "small_valid.h5"));
  EXPECT_EQ(
      ldemctl(auth + "--tls-server-name localhost --ca-cert " + cert.string() + " list").exit_code,
      0);
  // A plaintext client cannot talk to a TLS server.
  const Captured plain = ldemctl(auth + "--timeout 3s list");
  EXPECT_EQ(plain.exit_code, 4) << plain.err;
  const Captured missing = ldemctl(auth + "--ca-cert " + (dir_ / "none.pem").string() + " list");
  EXPECT_EQ(missing.exit_code, 7) << missing.err;
  EXPECT_NE(missing.err.find("none.pem"), std::string::npos) << missing.err;
}

}  // namespace

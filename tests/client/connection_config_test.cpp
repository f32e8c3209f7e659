// SPDX-License-Identifier: Apache-2.0
// Where ldemctl finds the server and its token, as `ldemctl config` shows:
// flags, then LDEM_SERVER / LDEM_TOKEN, then ~/.config/ldem/config, then
// the defaults; and clear errors for bad values.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>

#include "client/ldemd_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using ldem::testing::Captured;
using ldem::testing::field;
using ldem::testing::parse_json;

class ConnectionConfig : public ldem::testing::RemoteCliTest {
 protected:
  fs::path config_file() { return dir_ / "home" / ".config" / "ldem" / "config"; }
  void write_config(const std::string& text) {
    fs::create_directories(config_file().parent_path());
    std::ofstream(config_file()) << text;
  }
  fs::path token_file(const std::string& token, mode_t mode = 0600) {
    const fs::path p = write("token", token + "\n");
    chmod(p.c_str(), mode);
    return p;
  }
  google::protobuf::Value config(const std::string& flags = "") {
    const Captured c = ldemctl(flags + " config -o json");
    EXPECT_EQ(c.exit_code, 0) << c.err;
    return parse_json(c.out);
  }
};

TEST_F(ConnectionConfig, DefaultsWithNothingConfigured) {
  const auto c = config();
  EXPECT_EQ(field(c, "server").string_value(), "127.0.0.1:50551");
  EXPECT_EQ(field(c, "server_from").string_value(), "default");
  EXPECT_FALSE(field(c, "token_set").bool_value());
  EXPECT_FALSE(field(c, "tls").bool_value());
  EXPECT_EQ(field(c, "timeout_seconds").number_value(), 30);
  EXPECT_FALSE(field(c, "config_file_found").bool_value());
  EXPECT_EQ(field(c, "config_file").string_value(), config_file().string());
}

TEST_F(ConnectionConfig, FlagsBeatTheEnvironmentWhichBeatsTheConfigFile) {
  const fs::path token = token_file("from-file");
  write_config("# comment\nserver = file.example:1\ntoken_file = " + token.string() +
               "\ntimeout = 5s\ntls = true\n");
  auto c = config();
  EXPECT_EQ(field(c, "server").string_value(), "file.example:1");
  EXPECT_EQ(field(c, "server_from").string_value(), config_file().string() + ":2");
  EXPECT_TRUE(field(c, "token_set").bool_value());
  EXPECT_NE(field(c, "token_from").string_value().find(config_file().string() + ":3"),
            std::string::npos);
  EXPECT_EQ(field(c, "timeout_seconds").number_value(), 5);
  EXPECT_TRUE(field(c, "tls").bool_value());

  ::setenv("LDEM_SERVER", "env.example:2", 1);
  ::setenv("LDEM_TOKEN", "from-env", 1);
  c = config();
  EXPECT_EQ(field(c, "server").string_value(), "env.example:2");
  EXPECT_EQ(field(c, "server_from").string_value(), "LDEM_SERVER");
  EXPECT_EQ(field(c, "token_from").string_value(), "LDEM_TOKEN");

  c = config("--server flag.example:3 --token-file " + token.string() +
             " --timeout 250ms --no-tls");
  ::unsetenv("LDEM_SERVER");
  ::unsetenv("LDEM_TOKEN");
  EXPECT_EQ(field(c, "server").string_value(), "flag.example:3");
  EXPECT_EQ(field(c, "server_from").string_value(), "--server");
  EXPECT_EQ(field(c, "token_from").string_value(), "--token-file " + token.string());
  EXPECT_EQ(field(c, "timeout_seconds").number_value(), 0.25);
  EXPECT_FALSE(field(c, "tls").bool_value());
  // Global flags may also follow the command's name.
  const Captured after = ldemctl("config -o json --server late.example:4");
  EXPECT_EQ(field(parse_json(after.out), "server").string_value(), "late.example:4");
}

TEST_F(ConnectionConfig, TheTokenIsNeverPrinted) {
  const Captured c = ldemctl("--token-file " + token_file("s3cr3t-token").string() + " config");
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_EQ((c.out + c.err).find("s3cr3t-token"), std::string::npos);
  EXPECT_NE(c.out.find("token:           set"), std::string::npos) << c.out;
}

TEST_F(ConnectionConfig, ATokenFileOthersCanReadIsWarnedAbout) {
  const Captured c = ldemctl("--token-file " + token_file("t", 0644).string() + " config");
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_NE(c.err.find("can be read by other users"), std::string::npos) << c.err;
}

TEST_F(ConnectionConfig, BadSettingsNameTheFlagOrTheFileAndLine) {
  EXPECT_EQ(ldemctl("--token a --token-file b config").exit_code, 2);
  const Captured missing = ldemctl("--token-file " + (dir_ / "none").string() + " config");
  EXPECT_EQ(missing.exit_code, 7);
  EXPECT_NE(missing.err.find((dir_ / "none").string()), std::string::npos) << missing.err;
  const Captured timeout = ldemctl("--timeout 5 parsecs config");
  EXPECT_EQ(timeout.exit_code, 2);
  const Captured bad_timeout = ldemctl("--timeout -1s config");
  EXPECT_EQ(bad_timeout.exit_code, 2) << bad_timeout.err;
  EXPECT_NE(bad_timeout.err.find("--timeout"), std::string::npos) << bad_timeout.err;

  write_config("server = a:1\n\nsrever = b:2\n");
  const Captured unknown = ldemctl("config");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find(config_file().string() + ":3: unknown key `srever`"),
            std::string::npos)
      << unknown.err;
  write_config("tls = maybe\n");
  const Captured tls = ldemctl("config");
  EXPECT_EQ(tls.exit_code, 2);
  EXPECT_NE(tls.err.find(config_file().string() + ":1"), std::string::npos) << tls.err;
}

}  // namespace

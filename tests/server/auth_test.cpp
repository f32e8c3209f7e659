// SPDX-License-Identifier: Apache-2.0
// Bearer-token auth and TLS: missing and wrong tokens are UNAUTHENTICATED,
// another owner's job is NOT_FOUND for every call, each owner lists only its
// own jobs; without TLS and tokens the daemon binds loopback only.
#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

constexpr const char* kAlice = "alice-token-6f1c2d";
constexpr const char* kBob = "bob-token-93ab07";

class Auth : public ::testing::Test {
 protected:
  Auth() {
    tokens_ = dir_.path() / "tokens";
    std::ofstream(tokens_) << "# token owner\n"
                           << kAlice << " alice\n"
                           << kBob << " bob  # second\n";
    fs::permissions(tokens_, fs::perms::owner_read | fs::perms::owner_write);
  }
  TempDir dir_;
  fs::path tokens_;
};

TEST_F(Auth, MissingMalformedAndUnknownTokensAreUnauthenticated) {
  Daemon daemon({"--tokens-file", tokens_.string()});
  auto stub = daemon.stub();
  v1::ListJobsResponse response;
  {
    auto ctx = context();
    const grpc::Status s = stub->ListJobs(ctx.get(), v1::ListJobsRequest{}, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_NE(s.error_message().find("authorization"), std::string::npos) << s.error_message();
  }
  {
    auto ctx = context();
    ctx->AddMetadata("authorization", std::string("Basic ") + kAlice);
    const grpc::Status s = stub->ListJobs(ctx.get(), v1::ListJobsRequest{}, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_NE(s.error_message().find("Bearer"), std::string::npos) << s.error_message();
  }
  {
    auto ctx = context("not-a-token");
    const grpc::Status s = stub->ListJobs(ctx.get(), v1::ListJobsRequest{}, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_NE(s.error_message().find("unknown token"), std::string::npos) << s.error_message();
  }
  {
    v1::SubmitJobRequest request;
    *request.mutable_scenario() = small_scenario();
    v1::Job job;
    auto ctx = context("");
    EXPECT_EQ(stub->SubmitJob(ctx.get(), request, &job).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(watch(*stub, "x").status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(fetch(*stub, "x").status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  EXPECT_EQ(daemon.log_text().find("loopback only"), std::string::npos);
}

TEST_F(Auth, AnotherOwnersJobIsNotFoundForEveryCallAndListsShowOnlyOwnJobs) {
  Daemon daemon({"--tokens-file", tokens_.string()});
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, small_scenario(), kAlice);
  EXPECT_EQ(job.owner(), "alice");
  {
    v1::GetJobRequest r;
    r.set_job_id(job.job_id());
    v1::Job got;
    ASSERT_TRUE(stub->GetJob(context(kAlice).get(), r, &got).ok());
    auto ctx = context(kBob);
    const grpc::Status s = stub->GetJob(ctx.get(), r, &got);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_EQ(s.error_message(), "no job " + job.job_id());  // the same as for no job at all
  }
  EXPECT_EQ(watch(*stub, job.job_id(), 0, kBob).status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(watch(*stub, job.job_id(), 0, kAlice).status.ok());
  EXPECT_EQ(fetch(*stub, job.job_id(), 0, kBob).status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(fetch(*stub, job.job_id(), 0, kAlice).status.ok());
  {
    v1::CancelJobRequest r;
    r.set_job_id(job.job_id());
    v1::Job after;
    EXPECT_EQ(stub->CancelJob(context(kBob).get(), r, &after).error_code(),
              grpc::StatusCode::NOT_FOUND);
    v1::DeleteJobRequest d;
    d.set_job_id(job.job_id());
    v1::DeleteJobResponse deleted;
    EXPECT_EQ(stub->DeleteJob(context(kBob).get(), d, &deleted).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }
  const v1::Job bobs = submit(*stub, small_scenario(), kBob);
  v1::ListJobsResponse alice_list, bob_list;
  ASSERT_TRUE(stub->ListJobs(context(kAlice).get(), v1::ListJobsRequest{}, &alice_list).ok());
  ASSERT_TRUE(stub->ListJobs(context(kBob).get(), v1::ListJobsRequest{}, &bob_list).ok());
  ASSERT_EQ(alice_list.jobs_size(), 1);
  EXPECT_EQ(alice_list.jobs(0).job_id(), job.job_id());
  ASSERT_EQ(bob_list.jobs_size(), 1);
  EXPECT_EQ(bob_list.jobs(0).job_id(), bobs.job_id());
  // A request id is per owner: bob reusing alice's id gets his own job.
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();
  request.set_request_id("shared-id");
  v1::Job a, b;
  ASSERT_TRUE(stub->SubmitJob(context(kAlice).get(), request, &a).ok());
  ASSERT_TRUE(stub->SubmitJob(context(kBob).get(), request, &b).ok());
  EXPECT_NE(a.job_id(), b.job_id());
}

TEST_F(Auth, WithoutTlsOrTokensTheDaemonListensOnLoopbackOnlyAndSaysSo) {
  Daemon daemon({"--listen", "0.0.0.0:0"});
  const std::string log = daemon.log_text();
  EXPECT_NE(log.find("listening on loopback only"), std::string::npos) << log;
  EXPECT_NE(log.find("listening on 127.0.0.1:"), std::string::npos) << log;
}

TEST_F(Auth, ABadTokensFileStopsTheDaemonWithTheLine) {
  const fs::path bad = dir_.path() / "bad-tokens";
  std::ofstream(bad) << "just-one-word\n";
  fs::permissions(bad, fs::perms::owner_read | fs::perms::owner_write);
  const fs::path data = dir_.path() / "data";
  const int code = shell(std::string(LDEMD_PATH) + " --data-dir " + data.string() +
                         " --listen 127.0.0.1:0 --tokens-file " + bad.string() + " 2> " +
                         (dir_.path() / "err").string());
  EXPECT_EQ(code, 1);
  std::ifstream in(dir_.path() / "err");
  const std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find(bad.string() + ":1"), std::string::npos) << err;
}

TEST_F(Auth, TlsWithTokensServesClientsThatTrustTheCertificate) {
  const fs::path cert = dir_.path() / "cert.pem", key = dir_.path() / "key.pem";
  ASSERT_EQ(shell("openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
                  "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
                  key.string() + " -out " + cert.string() + " 2> /dev/null"),
            0);
  Daemon daemon(
      {"--tls-cert", cert.string(), "--tls-key", key.string(), "--tokens-file", tokens_.string()});
  std::ifstream in(cert);
  grpc::SslCredentialsOptions options;
  options.pem_root_certs.assign(std::istreambuf_iterator<char>(in), {});
  grpc::ChannelArguments args;
  args.SetSslTargetNameOverride("localhost");
  auto channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(daemon.port()),
                                           grpc::SslCredentials(options), args);
  auto stub = v1::JobService::NewStub(channel);
  v1::ListJobsResponse response;
  const grpc::Status ok = stub->ListJobs(context(kAlice).get(), v1::ListJobsRequest{}, &response);
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  // A plaintext client cannot talk to it.
  auto plain = daemon.stub();
  auto ctx = context(kAlice, 5s);
  EXPECT_EQ(plain->ListJobs(ctx.get(), v1::ListJobsRequest{}, &response).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

// ldemd's exit code and stderr when started with `args` (expected to refuse).
std::pair<int, std::string> refused_start(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "refused.err";
  const int code = shell(std::string(LDEMD_PATH) + " --data-dir " + (dir / "refused").string() +
                         " " + args + " 2> " + err.string());
  std::ifstream in(err);
  return {code, std::string((std::istreambuf_iterator<char>(in)), {})};
}

TEST_F(Auth, ATokensFileOthersCanReadOrWithAShortTokenIsRefusedAtStart) {
  fs::permissions(tokens_, fs::perms::others_read, fs::perm_options::add);
  const auto [loose_code, loose] =
      refused_start(dir_.path(), "--listen 127.0.0.1:0 --tokens-file " + tokens_.string());
  EXPECT_EQ(loose_code, 1);
  EXPECT_NE(loose.find("chmod o-rwx " + tokens_.string()), std::string::npos) << loose;

  const fs::path short_tokens = dir_.path() / "short-tokens";
  std::ofstream(short_tokens) << kAlice << " alice\nsecret bob\n";
  fs::permissions(short_tokens, fs::perms::owner_read | fs::perms::owner_write);
  const auto [short_code, short_err] =
      refused_start(dir_.path(), "--listen 127.0.0.1:0 --tokens-file " + short_tokens.string());
  EXPECT_EQ(short_code, 1);
  EXPECT_NE(short_err.find(short_tokens.string() + ":2: the token has 6 characters"),
            std::string::npos)
      << short_err;
  EXPECT_EQ(short_err.find("secret"), std::string::npos) << "the token is in the message";
}

TEST_F(Auth, AnonymousTlsOrCleartextTokensOffLoopbackAreRefusedUnlessAllowedAndThenWarned) {
  const fs::path cert = dir_.path() / "cert.pem", key = dir_.path() / "key.pem";
  ASSERT_EQ(shell("openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
                  "-keyout " +
                  key.string() + " -out " + cert.string() + " 2> /dev/null"),
            0);
  const std::string tls = "--tls-cert " + cert.string() + " --tls-key " + key.string();
  const auto [anonymous_code, anonymous] = refused_start(dir_.path(), "--listen 0.0.0.0:0 " + tls);
  EXPECT_EQ(anonymous_code, 2);
  EXPECT_NE(anonymous.find("tokens_file: is required to serve TLS on 0.0.0.0:0"), std::string::npos)
      << anonymous;
  const auto [cleartext_code, cleartext] =
      refused_start(dir_.path(), "--listen 0.0.0.0:0 --tokens-file " + tokens_.string());
  EXPECT_EQ(cleartext_code, 2);
  EXPECT_NE(cleartext.find("tls: is required to take bearer tokens on 0.0.0.0:0"),
            std::string::npos)
      << cleartext;
  // Said explicitly: it starts, and says what it allowed.
  Daemon allowed({"--listen", "0.0.0.0:0", "--tokens-file", tokens_.string(),
                  "--insecure-allow-plaintext-tokens"});
  EXPECT_NE(allowed.log_text().find("insecure_allow_plaintext_tokens: serving 0.0.0.0:0 without "
                                    "TLS; bearer tokens cross the network in cleartext"),
            std::string::npos)
      << allowed.log_text();
}

TEST_F(Auth, SighupReloadsTheTokensFileAndABadFileKeepsTheOldTokens) {
  Daemon daemon({"--tokens-file", tokens_.string()});
  auto stub = daemon.stub();
  v1::ListJobsResponse response;
  const std::string carol = "carol-token-91e0b4d6";
  EXPECT_EQ(stub->ListJobs(context(carol).get(), v1::ListJobsRequest{}, &response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // Alice's token is replaced by Carol's.
  std::ofstream(tokens_) << carol << " carol\n" << kBob << " bob\n";
  const auto reload_and_wait = [&](const std::string& line, std::size_t seen) {
    ASSERT_EQ(kill(daemon.pid(), SIGHUP), 0);
    const auto deadline = std::chrono::steady_clock::now() + scaled(10s);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string log = daemon.log_text();
      std::size_t count = 0;
      for (auto at = log.find(line); at != std::string::npos; at = log.find(line, at + 1)) ++count;
      if (count > seen) return;
      std::this_thread::sleep_for(20ms);
    }
    FAIL() << "no \"" << line << "\" in the log:\n" << daemon.log_text();
  };
  reload_and_wait("reloaded the tokens file", 0);
  EXPECT_TRUE(stub->ListJobs(context(carol).get(), v1::ListJobsRequest{}, &response).ok());
  EXPECT_EQ(stub->ListJobs(context(kAlice).get(), v1::ListJobsRequest{}, &response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  // A broken file is logged and changes nothing: nobody is locked out.
  std::ofstream(tokens_) << "one-word-only\n";
  reload_and_wait("kept the previous tokens", 0);
  EXPECT_TRUE(stub->ListJobs(context(carol).get(), v1::ListJobsRequest{}, &response).ok());
  // The daemon is still the same process, serving.
  EXPECT_EQ(stub->ListJobs(context(kBob).get(), v1::ListJobsRequest{}, &response).error_code(),
            grpc::StatusCode::OK);
}

}  // namespace
}  // namespace ldem::testing

// Who may call the viewer, and what a hostile client can hold: every route of the router (route_list(), not a
// list of our own) asked with a foreign Host and, for those that change the library, from another origin, as a
// "simple" text/plain request and without the page's token; the port bound exclusively; slow clients cut at
// their deadline while others are answered; request bodies capped; a library file replaced under the server.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "cli/cli_support.h"
#include "common/test_data.h"
#include "view/http_get.h"
#include "view/request_guard.h"
#include "view/routes.h"
#include "view/server.h"
#include "view_process.h"

namespace mw::testing {
namespace {

using Clock = std::chrono::steady_clock;

// A server running on its own thread until the object goes.
class RunningServer {
 public:
  explicit RunningServer(view::ServerOptions options) {
    auto started = view::ViewServer::start(options);
    EXPECT_TRUE(started.ok()) << (started ? "" : started.error().message);
    if (!started) return;
    server_ = std::move(*started);
    thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() {
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }
  view::ViewServer* operator->() { return server_.get(); }
  explicit operator bool() const { return server_ != nullptr; }

 private:
  std::unique_ptr<view::ViewServer> server_;
  std::thread thread_;
};

class ServerGuardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(MW_TEST_TMP) / ("ServerGuardTest." + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    library_ = make_walk_library(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  view::ServerOptions options() const { return view::ServerOptions{library_, "127.0.0.1", 0}; }
  std::filesystem::path dir_;
  std::filesystem::path library_;
};

// Whether the server has closed `fd` within `wait` (whatever it wrote before, read and dropped).
bool closed_within(int fd, std::chrono::milliseconds wait) {
  const Clock::time_point end = Clock::now() + wait;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
    if (left <= 0) return false;
    pollfd entry{fd, POLLIN, 0};
    if (poll(&entry, 1, static_cast<int>(left)) <= 0) return false;
    char buffer[4096];
    if (recv(fd, buffer, sizeof buffer, MSG_DONTWAIT) <= 0) return true;
  }
}

TEST(RequestGuard, AnswersOnlyItsOwnHostAndChangesOnlyFromItsPage) {
  const view::RequestGuard guard{view::allowed_hosts("127.0.0.1", 8470, {"studio.example.org"}), "t0ken"};
  for (const char* host :
       {"127.0.0.1:8470", "localhost:8470", "LOCALHOST:8470", "[::1]:8470", "studio.example.org:8470"}) {
    EXPECT_FALSE(view::refuse_request(guard, "GET", host, "", "", "")) << host;
  }
  for (const char* host : {"", "evil.example:8470", "127.0.0.1", "127.0.0.1:8471", "localhost.evil.example:8470"}) {
    const auto refusal = view::refuse_request(guard, "GET", host, "", "", "");
    ASSERT_TRUE(refusal) << host;
    EXPECT_EQ(refusal->status, 421) << host;
  }
  const auto post = [&](const char* origin, const char* type, const char* token) {
    const auto refusal = view::refuse_request(guard, "POST", "127.0.0.1:8470", origin, type, token);
    return refusal ? refusal->status : 0;
  };
  EXPECT_EQ(post("http://127.0.0.1:8470", "application/json", "t0ken"), 0);
  EXPECT_EQ(post("http://127.0.0.1:8470", "application/json; charset=utf-8", "t0ken"), 0);
  EXPECT_EQ(post("", "application/json", "t0ken"), 403);
  EXPECT_EQ(post("http://evil.example", "application/json", "t0ken"), 403);
  EXPECT_EQ(post("http://localhost:8470", "application/json", "t0ken"), 403);  // not the Host this request named
  EXPECT_EQ(post("http://127.0.0.1:8470", "text/plain", "t0ken"), 415);
  EXPECT_EQ(post("http://127.0.0.1:8470", "", "t0ken"), 415);
  EXPECT_EQ(post("http://127.0.0.1:8470", "application/json", ""), 403);
  EXPECT_EQ(post("http://127.0.0.1:8470", "application/json", "t0kem"), 403);
  EXPECT_EQ(view::refuse_request(guard, "DELETE", "127.0.0.1:8470", "", "application/json", "t0ken")->status, 403);
}

TEST(RequestGuard, TokensAreFreshAndLong) {
  const std::string a = view::random_token();
  const std::string b = view::random_token();
  EXPECT_EQ(a.size(), 64u);
  EXPECT_NE(a, b);
  EXPECT_TRUE(view::constant_time_equal(a, a));
  EXPECT_FALSE(view::constant_time_equal(a, b));
  EXPECT_FALSE(view::constant_time_equal(a, a.substr(1)));
}

TEST(RequestGuard, AWildcardAddressAnswersToTheMachinesAddresses) {
  const std::vector<std::string> hosts = view::allowed_hosts("0.0.0.0", 8080, {});
  EXPECT_NE(std::find(hosts.begin(), hosts.end(), "127.0.0.1:8080"), hosts.end());
  EXPECT_NE(std::find(hosts.begin(), hosts.end(), "localhost:8080"), hosts.end());
  EXPECT_EQ(std::find(hosts.begin(), hosts.end(), "0.0.0.0:8080"), hosts.end());
}

// Every route of the router, with a foreign Host: refused before it reads anything. With the right Host, every
// GET is answered (whatever its status) and every POST refused unless it comes from the page with its token.
TEST_F(ServerGuardTest, EveryRouteChecksWhoCalls) {
  RunningServer server(options());
  ASSERT_TRUE(server);
  const int port = server->port();
  const std::vector<view::RouteInfo> routes = view::route_list();
  ASSERT_GE(routes.size(), 15u);
  int posts = 0;
  for (const view::RouteInfo& route : routes) {
    SCOPED_TRACE(route.method + " " + route.example);
    const std::string path = route.example.substr(0, route.example.find('?'));
    EXPECT_TRUE(std::regex_match(path, std::regex(route.pattern))) << route.pattern;
    for (const std::string& host :
         {"evil.example:" + std::to_string(port), std::string("evil.example"), std::string()}) {
      std::map<std::string, std::string> headers = {{"Host", host}};  // an empty one sends no Host at all
      if (route.method == "POST") headers["Origin"] = "http://" + host;
      const HttpReply reply = http_request(port, route.method, route.example, "{}", headers);
      EXPECT_EQ(reply.status, 421) << host << ": " << reply.body;
      EXPECT_EQ(reply.body.find("walk"), std::string::npos);
    }
    if (route.method == "GET") {
      const HttpReply reply = http_get(port, route.example);
      EXPECT_NE(reply.status, 421);
      EXPECT_NE(reply.status, 403);
      EXPECT_NE(reply.status, 0);
      continue;
    }
    if (route.pattern == std::string("/oai")) {
      // The one POST that only reads: an OAI-PMH harvest with its arguments as a form, answered without the page's
      // token (its Host is checked above), and it changes nothing (checked below: nothing was stored).
      const HttpReply harvest =
          http_request(port, "POST", "/oai", "verb=Identify", {{"Content-Type", "application/x-www-form-urlencoded"}});
      EXPECT_EQ(harvest.status, 200) << harvest.body;
      EXPECT_NE(harvest.body.find("<Identify>"), std::string::npos) << harvest.body.substr(0, 300);
      continue;
    }
    ++posts;
    const std::string body = R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "planted"})";
    std::map<std::string, std::string> page = page_headers(port, server->token());
    EXPECT_EQ(http_request(port, "POST", route.example, body, {}).status, 403);  // no Origin, no token
    auto foreign = page;
    foreign["Origin"] = "http://evil.example";
    EXPECT_EQ(http_request(port, "POST", route.example, body, foreign).status, 403);
    auto simple = page;
    simple["Content-Type"] = "text/plain";
    EXPECT_EQ(http_request(port, "POST", route.example, body, simple).status, 415);
    auto tokenless = page;
    tokenless.erase("X-MotionWave-Token");
    EXPECT_EQ(http_request(port, "POST", route.example, body, tokenless).status, 403);
  }
  EXPECT_GE(posts, 1);
  // None of the refused requests stored anything; the page's own request does.
  EXPECT_EQ(nlohmann::json::parse(http_get(port, "/api/compositions").body)["compositions"].size(), 0u);
  const HttpReply saved =
      http_request(port, "POST", "/api/compose", R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "mine"})",
                   page_headers(port, server->token()));
  EXPECT_EQ(saved.status, 200) << saved.body;
  EXPECT_EQ(nlohmann::json::parse(http_get(port, "/api/compositions").body)["compositions"].size(), 1u);
}

TEST_F(ServerGuardTest, ThePageCarriesTheTokenAndEveryReplyItsHeaders) {
  RunningServer server(options());
  ASSERT_TRUE(server);
  const HttpReply page = http_get(server->port(), "/");
  ASSERT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("content=\"" + server->token() + "\""), std::string::npos);
  for (const HttpReply& reply : {page, http_get(server->port(), "/api/takes"), http_get(server->port(), "/nope")}) {
    EXPECT_EQ(reply.header("x-content-type-options"), "nosniff");
    EXPECT_EQ(reply.header("referrer-policy"), "no-referrer");
    EXPECT_EQ(reply.header("access-control-allow-origin"), "");
  }
  EXPECT_EQ(http_get(server->port(), "/main.js").header("cache-control"), "no-store");
  EXPECT_EQ(http_get(server->port(), "/vendor/three/build/three.module.js").header("cache-control"), "max-age=86400");
}

TEST_F(ServerGuardTest, APortInUseIsRefused) {
  RunningServer first(options());
  ASSERT_TRUE(first);
  view::ServerOptions again = options();
  again.port = first->port();
  auto second = view::ViewServer::start(again);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.error().message.find("in use"), std::string::npos) << second.error().message;
}

TEST_F(ServerGuardTest, SlowClientsAreCutAndOthersAnswered) {
  view::ServerOptions slow = options();
  slow.limits.workers = 4;
  slow.limits.request_deadline = std::chrono::milliseconds(1500);
  slow.limits.crowded_deadline = std::chrono::milliseconds(500);
  RunningServer server(slow);
  ASSERT_TRUE(server);
  const int port = server->port();
  // Twice as many clients as workers, each sending a byte of its request head every 200 ms: without deadlines
  // they would hold every worker for as long as they like.
  std::vector<int> clients;
  for (int k = 0; k < 8; ++k) clients.push_back(connect_loopback(port));
  std::atomic<bool> dripping{true};
  std::thread drip([&] {
    const std::string head = "GET /api/takes HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\nX-A: ";
    for (size_t k = 0; dripping; ++k) {
      for (int fd : clients) send(fd, k < head.size() ? &head[k] : "a", 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (int probe = 0; probe < 4; ++probe) {
    const HttpReply reply = http_get(port, "/api/takes");
    EXPECT_EQ(reply.status, 200) << "probe " << probe;
  }
  // Every slow client is cut, though it never stopped sending.
  int cut = 0;
  for (int fd : clients) cut += closed_within(fd, std::chrono::milliseconds(5000)) ? 1 : 0;
  dripping = false;
  drip.join();
  for (int fd : clients) close(fd);
  EXPECT_EQ(cut, 8);
}

TEST_F(ServerGuardTest, LargeBodiesAreRefused) {
  view::ServerOptions small = options();
  small.max_request_bytes = 4096;
  RunningServer server(small);
  ASSERT_TRUE(server);
  const std::string body = R"({"a": "take:1", "b": "take:1", "pad": ")" + std::string(8192, 'x') + "\"}";
  const HttpReply reply =
      http_request(server->port(), "POST", "/api/compose", body, page_headers(server->port(), server->token()));
  EXPECT_EQ(reply.status, 413);
  EXPECT_NE(reply.body.find("larger"), std::string::npos) << reply.body;
}

TEST_F(ServerGuardTest, AReplacedLibraryIsLeftAlone) {
  RunningServer server(options());
  ASSERT_TRUE(server);
  const int port = server->port();
  ASSERT_EQ(http_get(port, "/api/takes").status, 200);
  // Another library moved over the served one, as `mv new.db lib.db` does.
  const std::filesystem::path other = make_walk_library(dir_ / "other");
  std::filesystem::rename(other, library_);
  const auto before = std::filesystem::last_write_time(library_);
  const HttpReply read = http_get(port, "/api/takes");
  EXPECT_EQ(read.status, 503);
  EXPECT_NE(read.body.find("replaced"), std::string::npos) << read.body;
  const HttpReply write = http_request(port, "POST", "/api/compose",
                                       R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "into the new file"})",
                                       page_headers(port, server->token()));
  EXPECT_EQ(write.status, 503);
  EXPECT_EQ(std::filesystem::last_write_time(library_), before);
  EXPECT_FALSE(std::filesystem::exists(library_.string() + "-wal") &&
               std::filesystem::file_size(library_.string() + "-wal") > 0);
  // The new file is sound and holds no composition.
  const RunResult listed = run_motionwave({"--library", library_.string(), "list", "compositions"}, dir_);
  EXPECT_EQ(listed.status, 0) << listed.err;
  EXPECT_EQ(listed.out.find("into the new file"), std::string::npos);
  EXPECT_EQ(run_motionwave({"--library", library_.string(), "check"}, dir_).status, 0);
}

// What another process changes is seen at the next request: a composition deleted is no longer served, and the
// pose index is opened again (a stale one is refused, not used).
TEST_F(ServerGuardTest, ChangesByAnotherProcessAreSeen) {
  ASSERT_EQ(run_motionwave({"--library", library_.string(), "index", "build"}, dir_).status, 0);
  RunningServer server(options());
  ASSERT_TRUE(server);
  const int port = server->port();
  const HttpReply saved =
      http_request(port, "POST", "/api/compose", R"({"a": "take:1:0-100", "b": "take:1:150-300", "save": "phrase"})",
                   page_headers(port, server->token()));
  ASSERT_EQ(saved.status, 200) << saved.body;
  const int id = nlohmann::json::parse(saved.body)["saved_composition"].get<int>();
  ASSERT_EQ(http_get(port, "/api/compositions/" + std::to_string(id)).status, 200);
  ASSERT_EQ(http_get(port, "/api/query/pose?take=1&frame=10").status, 200);
  const RunResult deleted =
      run_motionwave({"--library", library_.string(), "delete", "composition", std::to_string(id)}, dir_);
  ASSERT_EQ(deleted.status, 0) << deleted.err;
  EXPECT_EQ(http_get(port, "/api/compositions/" + std::to_string(id)).status, 404);
  EXPECT_EQ(http_get(port, "/api/compositions/" + std::to_string(id) + "/motion.glb?body=stick").status, 404);
  // Another take imported: the index was built before it, so the viewer no longer answers from it.
  ASSERT_EQ(
      run_motionwave({"--library", library_.string(), "import", data_path("bvh/cmu131/131_03.bvh").string()}, dir_)
          .status,
      0);
  const HttpReply stale = http_get(port, "/api/query/pose?take=1&frame=10");
  EXPECT_EQ(stale.status, 404) << stale.body;
  EXPECT_NE(stale.body.find("index build"), std::string::npos) << stale.body;
}

}  // namespace
}  // namespace mw::testing

#include "view/connection_guard.h"

#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

// Last: httplib.h brings <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace mw::view {
namespace {

using Clock = std::chrono::steady_clock;

// One accepted connection. `socket` is a duplicate of the descriptor httplib serves: shutting it down ends the
// connection wherever httplib is blocked on it, and it keeps the socket (and so its number) from being reused
// until the connection's task has returned, so the watchdog can never cut a later connection by mistake.
struct Connection {
  int socket = -1;
  ino_t inode = 0;
  bool reading = true;      // sending its request (or idle between requests), under the deadline
  Clock::time_point since;  // when it started reading; set when a worker takes it
  bool started = false;     // taken by a worker
  bool cut = false;
  std::mutex* guard = nullptr;  // the queue's mutex, under which all of the above is read and written
};

thread_local Connection* current_connection = nullptr;

int local_port(int fd) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return -1;
  if (address.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&address)->sin_port);
  if (address.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&address)->sin6_port);
  return -1;
}

bool is_listening(int fd) {
  int value = 0;
  socklen_t length = sizeof value;
  return getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &value, &length) == 0 && value != 0;
}

class GuardedQueue final : public httplib::TaskQueue {
 public:
  GuardedQueue(const ConnectionLimits& limits, int port) : limits_(limits), port_(port) {
    for (int k = 0; k < std::max(1, limits_.workers); ++k) workers_.emplace_back([this] { work(); });
    watchdog_ = std::thread([this] { watch(); });
  }
  ~GuardedQueue() override { shutdown(); }

  // Called by httplib's listening thread right after accept(): the new connection is the one connected socket
  // on the server's port that is not tracked yet.
  void enqueue(std::function<void()> fn) override {
    auto connection = std::make_shared<Connection>();
    connection->guard = &mutex_;
    std::unique_lock lock(mutex_);
    const int fd = find_new_connection();
    if (fd >= 0) {
      struct stat status {};
      fstat(fd, &status);
      connection->socket = dup(fd);
      connection->inode = status.st_ino;
      if (connection->socket >= 0) tracked_.insert(connection->inode);
    }
    if (jobs_.size() >= limits_.max_waiting && connection->socket >= 0) {
      // Too many waiting: this one is closed at once (its task reads nothing and returns).
      ::shutdown(connection->socket, SHUT_RDWR);
      connection->cut = true;
    }
    jobs_.push_back({std::move(fn), std::move(connection)});
    lock.unlock();
    work_ready_.notify_one();
  }

  void shutdown() override {
    {
      std::unique_lock lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
      // Connections still reading are ended now, not at their deadline.
      for (Connection* connection : running_) {
        if (connection->reading && connection->socket >= 0) ::shutdown(connection->socket, SHUT_RDWR);
      }
    }
    work_ready_.notify_all();
    watch_wake_.notify_all();
    for (std::thread& worker : workers_) worker.join();
    watchdog_.join();
  }

 private:
  struct Job {
    std::function<void()> fn;
    std::shared_ptr<Connection> connection;
  };

  // Under mutex_.
  int find_new_connection() const {
    DIR* dir = opendir("/proc/self/fd");
    if (!dir) return -1;
    int found = -1;
    for (dirent* entry; (entry = readdir(dir)) != nullptr;) {
      char* end = nullptr;
      const long fd = std::strtol(entry->d_name, &end, 10);
      if (end == entry->d_name || *end != '\0' || fd == dirfd(dir)) continue;
      struct stat status {};
      if (fstat(static_cast<int>(fd), &status) != 0 || !S_ISSOCK(status.st_mode)) continue;
      if (tracked_.count(status.st_ino) != 0) continue;
      if (local_port(static_cast<int>(fd)) != port_ || is_listening(static_cast<int>(fd))) continue;
      found = static_cast<int>(fd);
      break;
    }
    closedir(dir);
    return found;
  }

  void work() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        work_ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
        job.connection->started = true;
        job.connection->since = Clock::now();
        running_.insert(job.connection.get());
        if (stopping_ && job.connection->socket >= 0) ::shutdown(job.connection->socket, SHUT_RDWR);
      }
      current_connection = job.connection.get();
      job.fn();
      current_connection = nullptr;
      std::unique_lock lock(mutex_);
      running_.erase(job.connection.get());
      if (job.connection->socket >= 0) {
        tracked_.erase(job.connection->inode);
        close(job.connection->socket);
      }
    }
  }

  // Cuts every connection that has been reading longer than its deadline, four times a second.
  void watch() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      watch_wake_.wait_for(lock, std::chrono::milliseconds(250));
      const auto deadline = jobs_.empty() ? limits_.request_deadline : limits_.crowded_deadline;
      const Clock::time_point now = Clock::now();
      for (Connection* connection : running_) {
        if (!connection->reading || connection->cut || connection->socket < 0) continue;
        if (now - connection->since < deadline) continue;
        ::shutdown(connection->socket, SHUT_RDWR);
        connection->cut = true;
      }
    }
  }

  ConnectionLimits limits_;
  int port_;
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable watch_wake_;
  std::deque<Job> jobs_;
  std::set<Connection*> running_;
  std::set<ino_t> tracked_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  std::thread watchdog_;
};

}  // namespace

httplib::TaskQueue* new_guarded_task_queue(const ConnectionLimits& limits, int port) {
  return new GuardedQueue(limits, port);
}

void connection_request_read() {
  if (current_connection == nullptr) return;
  std::unique_lock lock(*current_connection->guard);
  current_connection->reading = false;
}

void connection_reply_written() {
  if (current_connection == nullptr) return;
  std::unique_lock lock(*current_connection->guard);
  current_connection->reading = true;
  current_connection->since = Clock::now();
}

}  // namespace mw::view

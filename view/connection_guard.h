// The viewer's connections, guarded against clients that hold them: each connection is served by a worker of a
// fixed pool, and a connection still sending its request when its deadline passes is cut (the socket shut down),
// so that clients sending a header byte every few seconds cannot keep the workers from everyone else. While
// connections wait for a worker the deadline is shortened (idle keep-alive connections and slow senders go
// first), and past a cap on waiting connections new ones are refused at once. httplib itself is included only in
// the .cpp file; the server installs the queue as its httplib task queue.
#pragma once

#include <chrono>
#include <cstddef>

namespace httplib {
class TaskQueue;
}

namespace mw::view {

struct ConnectionLimits {
  int workers = 32;                                    // connections served at once
  size_t max_waiting = 256;                            // connections waiting for a worker before new ones are cut
  std::chrono::milliseconds request_deadline{10'000};  // to send a whole request (head and body)
  std::chrono::milliseconds crowded_deadline{2'000};   // the same while connections wait for a worker
};

// A task queue for httplib::Server::new_task_queue that serves the connections of the server listening on
// `port`. The caller owns the queue (httplib deletes it when the server stops).
httplib::TaskQueue* new_guarded_task_queue(const ConnectionLimits& limits, int port);

// Called by the server on the thread that serves a connection: the request has been read in full (its handler
// runs now), and its reply has been written (the connection may now wait for the next request, under the
// deadline again). Outside a guarded connection both do nothing.
void connection_request_read();
void connection_reply_written();

}  // namespace mw::view

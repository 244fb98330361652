// `motionwave view [--host H] [--port N] [--open]`: serves the library to a browser (view/: the JSON API and the
// page) until interrupted. The first line of standard output is the address.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/context.h"
#include "view/server.h"

extern char** environ;

namespace mw::cli {
namespace {

struct ViewOptions {
  std::string host = "127.0.0.1";
  int port = 8470;
  bool open = false;
  std::vector<std::string> allow_hosts;
};

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

// The program --open runs: $BROWSER when set (its first entry, if a colon-separated list), else xdg-open.
std::string browser_command() {
  const char* browser = std::getenv("BROWSER");
  const std::string wanted = browser ? std::string(browser).substr(0, std::string(browser).find(':')) : "";
  return wanted.empty() ? "xdg-open" : wanted;
}

// Opens the address in the desktop's browser (`PROGRAM URL`, PROGRAM from browser_command()); the server runs
// either way. Returns the child's id, or 0 when it could not be started.
pid_t open_in_browser(const Context& context, const std::string& url) {
  const std::string program = browser_command();
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(url.c_str()), nullptr};
  // The browser gets the usual signals back (the server blocks SIGINT and SIGTERM for its own threads).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int failed = posix_spawnp(&pid, program.c_str(), nullptr, &attributes, argv, environ);
  posix_spawnattr_destroy(&attributes);
  if (failed != 0) {
    context.error("view --open: cannot run " + program + "; open " + url + " yourself");
    return 0;
  }
  return pid;
}

int run_view(const Context& context, const ViewOptions& options) {
  if (!is_loopback(options.host)) {
    context.error("warning: serving on " + options.host +
                  ", not loopback: anyone who can reach this machine can read and change the library (it has no "
                  "accounts; keep it to a network you trust)");
  }
  // SIGINT and SIGTERM are taken by one thread, which stops the server; the server's threads never see them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  view::ServerOptions server_options{context.library_path, options.host, options.port};
  server_options.allow_hosts = options.allow_hosts;
  auto server = view::ViewServer::start(server_options);
  if (!server) {
    context.error("view: " + server.error().message);
    return kExitFailure;
  }
  *context.out << (*server)->url() << std::endl;
  *context.err << "motionwave: serving " << context.library_path.string() << " at " << (*server)->url()
               << " (Ctrl-C stops)" << std::endl;
  const pid_t browser = options.open ? open_in_browser(context, (*server)->url()) : 0;
  view::ViewServer* running = server->get();
  // The server's stop() does nothing before it is listening, so a signal that comes that early is acted on
  // again until run() returns; run() returning on its own wakes the stopper with a signal of its own.
  std::atomic<bool> finished{false};
  std::thread stopper([running, stop_signals, &finished] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    while (!finished) {
      running->stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  running->run();
  finished = true;
  pthread_kill(stopper.native_handle(), SIGTERM);  // blocked here, so it waits for the stopper's sigwait
  stopper.join();
  if (browser > 0) waitpid(browser, nullptr, WNOHANG);  // reaped if done; a browser still open is left running
  *context.err << "motionwave: view stopped" << std::endl;
  return kExitOk;
}

}  // namespace

void add_view_command(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand(
      "view", "Serve the library to a browser: play, reverse and step motions on a body beside their scores");
  view->add_option("--host", options->host, "Address to listen on (loopback unless you ask; others get a warning)")
      ->capture_default_str();
  view->add_option("--port", options->port, "Port (0 picks a free one)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  view->add_option("--allow-host", options->allow_hosts,
                   "Another name the server answers to in the Host header (a DNS name of this machine, a proxy's); "
                   "any other is refused")
      ->type_name("NAME");
  view->add_flag("--open", options->open,
                 "Open the address in the desktop's browser: runs $BROWSER URL, else xdg-open URL");
  view->footer(
      "Examples:\n"
      "  motionwave view\n"
      "  motionwave view --library demo/motionwave.db --port 0\n"
      "  motionwave view --host 0.0.0.0 --port 8080 --allow-host studio.example.org\n"
      "  motionwave view --open            # runs $BROWSER URL, or xdg-open URL\n"
      "The first line of standard output is the address, e.g. http://127.0.0.1:8470/; Ctrl-C stops the server.");
  commands.push_back({view, [&context, options] { return run_view(context, *options); }});
}

}  // namespace mw::cli

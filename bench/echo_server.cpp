// The floor of the HTTP layer for bench/load.sh: a cpp-httplib server that answers POST /echo
// with the JSON body it got, configured like cbtreq serve (thread pool, TCP_NODELAY).
#include <cstdlib>
#include <iostream>

#include <httplib.h>

int main(int argc, char** argv) {
  int port = argc > 1 ? std::atoi(argv[1]) : 18090;
  httplib::Server svr;
  svr.new_task_queue = [] { return new httplib::ThreadPool(128); };
  svr.set_tcp_nodelay(true);
  svr.Post("/echo",
           [](const httplib::Request& req, httplib::Response& res) { res.set_content(req.body, "application/json"); });
  if (!svr.listen("127.0.0.1", port)) {
    std::cerr << "echo_server: cannot listen on " << port << "\n";
    return 1;
  }
}

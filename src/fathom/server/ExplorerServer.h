#pragma once
// The explorer's local web server (docs/api.md): the page embedded in the binary and the HTTP API
// over one Exploration at a time, bound to 127.0.0.1, guarded by an AccessPolicy (token, Host) and
// FileRoots (what may be opened or written). Each client's newest render wins: a render still
// running for the same client is cancelled. A front end (`fathom serve`, a binding) makes one,
// binds it, prints url() and calls run() until stop().
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fathom/document/TransferFunction.h"

namespace fathom {

struct ServerOptions {
  int port = 8765;                                // 0: any free port
  std::vector<std::filesystem::path> files;       // opened first: files[0]
  std::vector<std::filesystem::path> roots;       // folders whose volumes may be opened and where documents may be saved
  std::optional<TransferFunction> document;       // the first document (default: empty chain)
  std::string token;                              // empty: a random one
  size_t maxBodyBytes = size_t(4) << 20;
  int workers = 16;                               // requests served at once; more wait in line
  uint64_t memoryBudget = 0;                      // the session's caches; 0 = the default
};

class ExplorerServer {
 public:
  // Reads the first file (errors as readVolume's) and checks roots and files (IoError).
  explicit ExplorerServer(ServerOptions options);
  ~ExplorerServer();
  ExplorerServer(const ExplorerServer&) = delete;
  ExplorerServer& operator=(const ExplorerServer&) = delete;

  // Binds 127.0.0.1:port (a free port for 0) and returns it; throws IoError when it is taken.
  int bind();
  // http://127.0.0.1:P/?token=T
  std::string url() const;
  const std::string& token() const;
  // Serves until stop() (from another thread; returns at once if never bound).
  void run();
  void stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace fathom

#pragma once
// Server-sent events to every page that listens (/api/events): progress of long work, document
// changes, render timings. Each listener has a bounded queue; a listener that stops reading loses
// its oldest events rather than holding memory.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace fathom {

class EventStream {
 public:
  class Listener {
   public:
    // The next event as SSE text ("event: E\ndata: {...}\n\n"), or nothing after `timeoutMs` or
    // once the stream closed (then closed() is true).
    std::optional<std::string> next(int timeoutMs);
    bool closed() const;

   private:
    friend class EventStream;
    EventStream* stream_ = nullptr;
    std::deque<std::string> queue_;
  };

  static constexpr size_t kMaxListeners = 16;
  static constexpr size_t kMaxQueued = 256;

  // Null when kMaxListeners listen already.
  std::shared_ptr<Listener> listen();
  void forget(const std::shared_ptr<Listener>& listener);
  void publish(const std::string& event, const nlohmann::json& data);
  // Wakes every listener for the last time (the server stops).
  void close();

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::shared_ptr<Listener>> listeners_;
  bool closed_ = false;
};

}  // namespace fathom

#include "fathom/server/EventStream.h"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>

namespace fathom {

std::shared_ptr<EventStream::Listener> EventStream::listen() {
  std::lock_guard lock(mutex_);
  if (closed_ || listeners_.size() >= kMaxListeners) return nullptr;
  auto listener = std::make_shared<Listener>();
  listener->stream_ = this;
  listeners_.push_back(listener);
  return listener;
}

void EventStream::forget(const std::shared_ptr<Listener>& listener) {
  std::lock_guard lock(mutex_);
  std::erase(listeners_, listener);
}

void EventStream::publish(const std::string& event, const nlohmann::json& data) {
  std::string text = "event: " + event + "\ndata: " + data.dump() + "\n\n";
  std::lock_guard lock(mutex_);
  for (const auto& listener : listeners_) {
    if (listener->queue_.size() >= kMaxQueued) listener->queue_.pop_front();
    listener->queue_.push_back(text);
  }
  changed_.notify_all();
}

void EventStream::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  changed_.notify_all();
}

std::optional<std::string> EventStream::Listener::next(int timeoutMs) {
  std::unique_lock lock(stream_->mutex_);
  stream_->changed_.wait_for(lock, std::chrono::milliseconds(timeoutMs),
                             [&] { return stream_->closed_ || !queue_.empty(); });
  if (queue_.empty()) return std::nullopt;
  std::string text = std::move(queue_.front());
  queue_.pop_front();
  return text;
}

bool EventStream::Listener::closed() const {
  std::lock_guard lock(stream_->mutex_);
  return stream_->closed_;
}

}  // namespace fathom

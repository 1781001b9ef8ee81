#include <mmeloc/dds/handshake_watch.hpp>

namespace mmeloc::dds {

void HandshakeWatch::discovered(const std::string& guid, const std::string& name,
                                Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, inserted] = peers_.try_emplace(guid, Peer{name, now, State::kPending});
  if (!inserted && it->second.name.empty()) it->second.name = name;
}

HandshakeWatch::Completed HandshakeWatch::authorized(const std::string& guid,
                                                    Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, inserted] = peers_.try_emplace(guid, Peer{"", now, State::kAuthorized});
  if (inserted) return {guid, std::chrono::nanoseconds{0}};
  it->second.state = State::kAuthorized;
  return {it->second.name.empty() ? guid : it->second.name,
          std::chrono::duration_cast<std::chrono::nanoseconds>(now - it->second.discovered_at)};
}

void HandshakeWatch::refused(const std::string& guid, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  peers_.try_emplace(guid, Peer{"", now, State::kRefused}).first->second.state = State::kRefused;
}

void HandshakeWatch::removed(const std::string& guid) {
  std::lock_guard<std::mutex> lock(mutex_);
  peers_.erase(guid);
}

std::vector<StalledHandshake> HandshakeWatch::stalled(Clock::time_point now,
                                                      std::chrono::nanoseconds timeout) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<StalledHandshake> out;
  for (const auto& [guid, peer] : peers_) {
    const auto age = std::chrono::duration_cast<std::chrono::nanoseconds>(now - peer.discovered_at);
    if (peer.state == State::kPending && age >= timeout) {
      out.push_back({peer.name.empty() ? guid : peer.name, guid, age});
    }
  }
  return out;
}

std::size_t HandshakeWatch::authorized_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [guid, peer] : peers_) n += peer.state == State::kAuthorized ? 1 : 0;
  return n;
}

std::size_t HandshakeWatch::refused_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [guid, peer] : peers_) n += peer.state == State::kRefused ? 1 : 0;
  return n;
}

bool stall_warrants_restart(const StalledHandshake& stall) {
  return stall.peer != "airport/monitor";
}

}  // namespace mmeloc::dds

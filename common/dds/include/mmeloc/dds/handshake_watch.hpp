#pragma once
// The DDS Security handshakes of one participant: which secured peers were discovered and have not
// yet authenticated, and since when. Debian 12's Fast DDS 2.9.1 can leave a pair of secured
// participants whose handshake never completes (a data race fixed upstream in 2.9.2): both run,
// neither matches any endpoint of the other, and nothing in the library reports it. This record is
// how a service notices and restarts (a fresh participant handshakes anew). DDS-free; the
// participant's listener feeds it (participant.cpp).

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace mmeloc::dds {

/// [s] A secured peer still not authenticated this long after its discovery has a stalled
/// handshake. A handshake is three messages and a few ECDSA and DH operations, from 7 ms when no
/// message is lost; under two busy loops on two cores, 531 handshakes of the secure airport test took
/// median 0.36 s, p99 2.0 s, at most 2.2 s (lost messages are resent after 1 s). The bound is
/// longer than the participant lease of config/qos/mmeloc_qos.xml (10 s), so that a peer that
/// died mid-handshake is removed before it could be called stalled: 12 s.
inline constexpr std::chrono::seconds kHandshakeTimeout{12};

/// A secured peer discovered `age` ago whose handshake has not completed.
struct StalledHandshake {
  std::string peer;  ///< the peer's participant name ("A/optimizer"), or its GUID if it has none
  std::string guid;
  std::chrono::nanoseconds age{0};
};

class HandshakeWatch {
 public:
  using Clock = std::chrono::steady_clock;

  /// A peer announced itself (SPDP). A peer already authenticated or refused keeps its state (the
  /// library may report discovery after authentication); a peer seen again after removal starts a
  /// new handshake.
  void discovered(const std::string& guid, const std::string& name, Clock::time_point now);
  struct Completed {
    std::string peer;              ///< its name, or its GUID if its discovery was not seen
    std::chrono::nanoseconds took; ///< since its discovery (zero if that was not seen)
  };
  /// Its handshake completed.
  Completed authorized(const std::string& guid, Clock::time_point now);
  /// Its handshake failed (no or invalid certificates, permissions refused): not a stall.
  void refused(const std::string& guid, Clock::time_point now);
  /// It left (or its lease expired).
  void removed(const std::string& guid);

  /// Peers discovered at least `timeout` before `now` and neither authorized nor refused.
  std::vector<StalledHandshake> stalled(Clock::time_point now,
                                        std::chrono::nanoseconds timeout) const;
  std::size_t authorized_count() const;
  std::size_t refused_count() const;

 private:
  enum class State { kPending, kAuthorized, kRefused };
  struct Peer {
    std::string name;
    Clock::time_point discovered_at;
    State state = State::kPending;
  };

  mutable std::mutex mutex_;
  std::map<std::string, Peer> peers_;  // by GUID
};

/// Whether a stall with `peer` (a participant name) is a reason for a service to restart: every
/// peer but the airport's monitors ("airport/monitor", topic tools an operator starts and stops
/// at will), whose own stalls they handle themselves.
bool stall_warrants_restart(const StalledHandshake& stall);

}  // namespace mmeloc::dds

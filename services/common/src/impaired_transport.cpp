#include "echelon/common/impaired_transport.hpp"

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <set>
#include <stdexcept>
#include <thread>

namespace echelon::dds {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

WireImpairment::WireImpairment(std::uint32_t self, formation::NetworkSpec network)
    : self_(self),
      network_(std::move(network)),
      rng_(network_.seed * 0x9e3779b97f4a7c15ULL + self) {}

void WireImpairment::learn(const GuidPrefix& prefix, std::uint32_t robot) {
  std::lock_guard<std::mutex> lock(mutex_);
  robot_of_[prefix] = robot;
}

void WireImpairment::set(std::optional<std::uint32_t> from, const formation::LinkImpairment& im) {
  std::lock_guard<std::mutex> lock(mutex_);
  network_.links.push_back({from, self_, im});  // a later rule replaces earlier ones
}

formation::LinkImpairment WireImpairment::between(std::uint32_t from) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return network_.between(from, self_);
}

WireImpairment::Fate WireImpairment::decide(const std::uint8_t* prefix, std::size_t size,
                                            std::chrono::steady_clock::time_point now) {
  GuidPrefix key;
  std::memcpy(key.data(), prefix, key.size());
  std::lock_guard<std::mutex> lock(mutex_);
  const auto who = robot_of_.find(key);
  if (who == robot_of_.end()) return {};
  const formation::LinkImpairment im = network_.between(who->second, self_);
  Fate f;
  f.impaired = true;
  ++counters_.impaired;
  double loss = im.loss;
  if (im.burst) {
    bool& bad = bad_[who->second];
    bad =
        bad ? uniform_(rng_) >= im.burst->p_bad_to_good : uniform_(rng_) < im.burst->p_good_to_bad;
    loss = bad ? im.burst->loss_bad : im.burst->loss_good;
  }
  const auto delay = [&] { return std::max(0.0, im.delay_ms + im.jitter_ms * gauss_(rng_)); };
  f.drop = uniform_(rng_) < loss;
  f.delay_ms = delay();
  if (im.bandwidth_kbps > 0.0 && !f.drop) {
    // Serialized behind what is on the link already; a datagram that would wait more than a
    // second (a full buffer) is dropped.
    auto& free_at = free_at_[who->second];
    const auto start = std::max(now, free_at);
    const double queued_ms = std::chrono::duration<double, std::milli>(start - now).count();
    if (queued_ms > 1000.0) {
      f.drop = true;
    } else {
      const double send_ms = static_cast<double>(size) * 8.0 / im.bandwidth_kbps;
      free_at = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double, std::milli>(send_ms));
      f.delay_ms += queued_ms + send_ms;
    }
  }
  if (uniform_(rng_) < im.duplicate) {
    f.copy_delay_ms = delay();
    ++counters_.duplicated;
  }
  if (f.drop) ++counters_.dropped;
  return f;
}

WireImpairment::Counters WireImpairment::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

namespace {

using Clock = std::chrono::steady_clock;

class ImpairedDescriptor : public rtps::ChainingTransportDescriptor {
 public:
  ImpairedDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> low,
                     std::shared_ptr<WireImpairment> wire)
      : ChainingTransportDescriptor(std::move(low)), wire_(std::move(wire)) {}
  rtps::TransportInterface* create_transport() const override;

 private:
  std::shared_ptr<WireImpairment> wire_;
};

class ImpairedTransport : public rtps::ChainingTransport {
 public:
  ImpairedTransport(const ImpairedDescriptor& d, std::shared_ptr<WireImpairment> wire)
      : ChainingTransport(d), descriptor_(d), wire_(std::move(wire)), timer_([this] { run(); }) {}

  ~ImpairedTransport() override { stop(); }

  rtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low->send(buffer, size, begin, end, timeout);  // impaired where it is received
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    // An RTPS message: "RTPS", version (2), vendor (2), the sender's GUID prefix (12).
    // Deliveries into the library are one at a time (deliver_), whether they come now on this
    // receive thread or later on the timer thread: a receiver's message state is not made for
    // two at once.
    if (size < 20 || std::memcmp(buffer, "RTPS", 4) != 0) {
      std::lock_guard<std::mutex> deliver(deliver_);
      next->OnDataReceived(buffer, size, local, remote);
      return;
    }
    const WireImpairment::Fate f = wire_->decide(buffer + 8, size);
    if (!f.impaired || (!f.drop && f.delay_ms == 0.0 && !f.copy_delay_ms)) {
      if (f.drop) return;
      std::lock_guard<std::mutex> deliver(deliver_);
      next->OnDataReceived(buffer, size, local, remote);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    const auto hold = [&](double delay_ms) {
      Held h{Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double, std::milli>(delay_ms)),
             std::vector<octet>(buffer, buffer + size), next, local, remote};
      queue_.insert(std::upper_bound(queue_.begin(), queue_.end(), h,
                                     [](const Held& a, const Held& b) { return a.due < b.due; }),
                    std::move(h));
    };
    if (!f.drop) hold(f.delay_ms);
    if (f.copy_delay_ms) hold(*f.copy_delay_ms);
    cv_.notify_all();
  }

  bool OpenInputChannel(const Locator_t& locator, rtps::TransportReceiverInterface* receiver,
                        uint32_t max_message_size) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_.erase(locator);
    }
    return ChainingTransport::OpenInputChannel(locator, receiver, max_message_size);
  }

  bool CloseInputChannel(const Locator_t& locator) override {
    {
      // What is queued for this channel must not reach its receiver, which the library
      // destroys next; a delivery under way finishes first (deliver_ is held during it).
      std::lock_guard<std::mutex> deliver(deliver_);
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.erase(std::remove_if(queue_.begin(), queue_.end(),
                                  [&](const Held& h) { return h.local == locator; }),
                   queue_.end());
      closed_.insert(locator);
    }
    return ChainingTransport::CloseInputChannel(locator);
  }

  void shutdown() override {
    stop();
    low_level_transport_->shutdown();
  }

 private:
  struct Held {
    Clock::time_point due;
    std::vector<octet> data;
    rtps::TransportReceiverInterface* next;
    Locator_t local, remote;
  };

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      queue_.clear();
    }
    cv_.notify_all();
    if (timer_.joinable()) timer_.join();
  }

  // The timer thread: hands each held datagram to its receiver when it is due.
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (queue_.empty()) {
        cv_.wait(lock);
        continue;
      }
      if (Clock::now() < queue_.front().due) {
        cv_.wait_until(lock, queue_.front().due);
        continue;
      }
      Held h = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      {
        std::lock_guard<std::mutex> deliver(deliver_);
        bool open = false;
        {
          // Its channel may have closed between taking it off the queue and now.
          std::lock_guard<std::mutex> check(mutex_);
          open = !stopping_ && !closed_.count(h.local);
        }
        if (open)
          h.next->OnDataReceived(h.data.data(), static_cast<uint32_t>(h.data.size()), h.local,
                                 h.remote);
      }
      lock.lock();
    }
  }

  ImpairedDescriptor descriptor_;
  std::shared_ptr<WireImpairment> wire_;
  std::mutex mutex_;    // the queue
  std::mutex deliver_;  // held while a datagram is handed to its receiver
  std::condition_variable cv_;
  std::deque<Held> queue_;  // by due time
  std::set<Locator_t> closed_;
  bool stopping_ = false;
  std::thread timer_;
};

rtps::TransportInterface* ImpairedDescriptor::create_transport() const {
  return new ImpairedTransport(*this, wire_);
}

}  // namespace

void impair_transports(fdds::DomainParticipantQos& qos, std::shared_ptr<WireImpairment> wire) {
  std::vector<std::shared_ptr<rtps::TransportDescriptorInterface>> out;
  for (const auto& t : qos.transport().user_transports)
    if (std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t))
      out.push_back(std::make_shared<ImpairedDescriptor>(t, wire));
  if (out.empty())
    throw std::runtime_error(
        "network.model transport: the participant profile has no UDPv4 transport to impair");
  qos.transport().user_transports = out;
  qos.transport().use_builtin_transports = false;
}

}  // namespace echelon::dds

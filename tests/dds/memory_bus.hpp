#pragma once
// The in-memory transport of the stepping shell's tests (tests/dds/test_stepping_*.cpp): topics whose every
// subscription is delivered by its own thread, as a DDS reader's listener would be, and run control in memory
// (MemoryLink). No Fast DDS participant exists here.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "tandem/dds/stepping_shell.hpp"

namespace tandem_test {


/// One subscription: a queue and the thread that delivers it (a lost sample is dropped at publication).
template <class T>
class Delivery {
 public:
  Delivery(std::function<void(const T&)> on_sample, double loss, unsigned seed)
      : on_sample_(std::move(on_sample)), loss_(loss), rng_(seed), thread_([this] { loop(); }) {}
  ~Delivery() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      done_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  void push(const T& s) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (loss_ > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < loss_) {
        ++lost_;
        return;
      }
      queue_.push_back(s);
    }
    cv_.notify_one();
  }
  std::uint64_t lost() const {
    std::lock_guard<std::mutex> lk(mu_);
    return lost_;
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lk(mu_);
    for (;;) {
      cv_.wait(lk, [this] { return done_ || !queue_.empty(); });
      if (queue_.empty()) return;
      T s = std::move(queue_.front());
      queue_.pop_front();
      lk.unlock();
      on_sample_(s);
      lk.lock();
    }
  }
  std::function<void(const T&)> on_sample_;
  double loss_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  bool done_{false};
  std::uint64_t lost_{0};
  std::mt19937 rng_;
  std::thread thread_;
};

/// A topic: every published sample goes to every subscription.
template <class T>
class Topic {
 public:
  void subscribe(std::function<void(const T&)> on_sample, double loss = 0.0, unsigned seed = 1) {
    subs_.push_back(std::make_unique<Delivery<T>>(std::move(on_sample), loss, seed));
  }
  void publish(const T& s) {
    for (auto& d : subs_) d->push(s);
  }
  std::uint64_t lost() const {
    std::uint64_t n = lost_;
    for (const auto& d : subs_) n += d->lost();
    return n;
  }
  void close() {  // joins the delivery threads
    lost_ = lost();
    subs_.clear();
  }

 private:
  std::vector<std::unique_ptr<Delivery<T>>> subs_;
  std::uint64_t lost_{0};  // of the closed subscriptions
};

/// The participants of one in-memory run that have finished theirs (the ground station's stop once all have).
struct Finishers {
  std::mutex mu{};
  std::condition_variable cv{};
  int done{0};
  int expected{1};
};

/// Run control in memory: the run starts at once; the recorder's progress is what the test sets. A finished
/// participant lingers, re-publishing its latest outputs (as over DDS: a peer may still miss them), until every
/// participant of the run has finished.
class MemoryLink final : public tandem::dds::RunLink {
 public:
  explicit MemoryLink(std::int64_t recorded = 1 << 30, Finishers* finishers = nullptr)
      : recorded_(recorded), finishers_(finishers ? finishers : &own_) {}
  tandem::dds::JoinResult join(std::unique_lock<std::mutex>&, const std::function<std::string()>& unmatched) override {
    tandem::dds::JoinResult r;
    r.error = unmatched();
    r.ok = r.error.empty();
    r.run_id = "memory";
    r.t0 = std::chrono::steady_clock::now();
    return r;
  }
  std::optional<tandem::dds::RunStop> stop() const override {
    std::lock_guard<std::mutex> lk(mu_);
    return stop_;
  }
  std::string lost_peer(const std::vector<tandem::dds::Role>&) const override { return ""; }
  std::int64_t recorded_steps() const override { return recorded_.load(); }
  void finish(std::unique_lock<std::mutex>& lk, bool ok, const std::string& message, const tandem::dds::NodeStats& stats,
              double linger_s, const std::function<void()>& resend) override {
    finished_ok = ok;
    finished_message = message;
    finished_stats = stats;
    lk.unlock();
    std::unique_lock<std::mutex> f(finishers_->mu);
    ++finishers_->done;
    finishers_->cv.notify_all();
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s);
    while (finishers_->done < finishers_->expected && std::chrono::steady_clock::now() < give_up) {
      if (resend) {
        f.unlock();
        resend();
        f.lock();
      }
      finishers_->cv.wait_for(f, std::chrono::milliseconds(2));  // the resend interval
    }
    f.unlock();
    lk.lock();
  }
  void set_stop(tandem::dds::RunStop s) {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = std::move(s);
  }

  bool finished_ok{false};
  std::string finished_message;
  tandem::dds::NodeStats finished_stats;

 private:
  std::atomic<std::int64_t> recorded_;
  Finishers own_;
  Finishers* finishers_;
  mutable std::mutex mu_;
  std::optional<tandem::dds::RunStop> stop_;
};


/// A logger that writes nowhere.
inline std::shared_ptr<spdlog::logger> quiet_logger(const std::string& name) {
  return std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::null_sink_mt>());
}

}  // namespace tandem_test

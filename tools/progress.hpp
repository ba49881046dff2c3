// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the lmp authors
#pragma once

// A progress bar on stderr for long jobs: done / total, rate (or seconds per piece, for slow
// work) and time left, redrawn at most every 0.2 s. Thread-safe: workers call add() as they finish pieces of work.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace lmp::cli {

class ProgressBar {
 public:
  ProgressBar(std::string what, std::size_t total, std::size_t already_done = 0)
      : what_(std::move(what)), total_(total), done_(already_done), start_done_(already_done) {
    draw(true);
  }
  ~ProgressBar() { finish(); }

  void add(std::size_t n) {
    done_ += n;
    draw(false);
  }
  void finish() {
    if (finished_.exchange(true)) return;
    draw(true);
    std::fputc('\n', stderr);
  }

 private:
  void draw(bool force) {
    const std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const std::size_t done = done_;
    const double rate = seconds > 0 ? double(done - start_done_) / seconds : 0;
    const double fraction = total_ ? double(done) / double(total_) : 1;
    std::string bar(30, ' ');
    for (std::size_t i = 0; i < std::size_t(fraction * 30 + 1e-9) && i < 30; ++i) bar[i] = '#';
    char eta[32] = "--:--";
    if (rate > 0 && done < total_) {
      const auto left = static_cast<long long>(double(total_ - done) / rate);
      std::snprintf(eta, sizeof eta, "%lld:%02lld:%02lld", left / 3600, left / 60 % 60, left % 60);
    } else if (done >= total_) {
      std::snprintf(eta, sizeof eta, "done");
    }
    // Slow work (a path experiment's pair takes a minute) reads better as seconds per piece.
    char pace[32] = "--";
    if (rate >= 1) {
      std::snprintf(pace, sizeof pace, "%.0f/s", rate);
    } else if (rate > 0) {
      std::snprintf(pace, sizeof pace, "%.0f s each", 1 / rate);
    }
    std::fprintf(stderr, "\r%s [%s] %zu/%zu  %s  ETA %s   ", what_.c_str(), bar.c_str(), done, total_, pace, eta);
    std::fflush(stderr);
  }

  std::string what_;
  std::size_t total_;
  std::atomic<std::size_t> done_;
  std::size_t start_done_;
  std::atomic<bool> finished_{false};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace lmp::cli

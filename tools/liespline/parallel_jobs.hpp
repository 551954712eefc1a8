#pragma once
// The commands' image loops (detect, simulate --render): `count` independent jobs on `threads`
// workers, with a progress bar on stderr and the same error whatever the thread count.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace liespline::cli {

/// Runs job(k, worker) once for every k in [0, count), on min(threads, count) workers (worker in
/// [0, that), so that a worker can own state such as a detector). When jobs throw, the jobs after
/// the first failing one in k order are skipped where they have not started, and that job's
/// exception is rethrown once every worker has stopped: the error does not depend on the thread
/// count. With `progress_label`, a thread of its own redraws "label [###...] n/count images"
/// on stderr every 100 ms.
inline void run_parallel_jobs(std::size_t count, int threads, const std::function<void(std::size_t, int)>& job,
                              const char* progress_label = nullptr) {
  if (count == 0) return;
  const int workers = static_cast<int>(std::min<std::size_t>(std::size_t(std::max(threads, 1)), count));
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<std::size_t> stop_after{count};  // jobs from here on are skipped
  std::atomic<int> finished{0};
  std::mutex error_mutex;
  std::size_t error_job = count;  // the first failing job in k order (guarded by error_mutex)
  std::exception_ptr error;

  const auto work = [&](int worker) {
    for (std::size_t k = next++; k < count && k < stop_after.load(); k = next++) {
      try {
        job(k, worker);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (k < error_job) {
          error_job = k;
          error = std::current_exception();
          stop_after = k;
        }
      }
      ++done;
    }
    ++finished;
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  std::thread bar;
  if (progress_label != nullptr) {
    bar = std::thread([&] {
      const auto start = std::chrono::steady_clock::now();
      for (bool last = false; !last;) {
        last = finished.load() == workers;
        const std::size_t n = done.load();
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        constexpr std::size_t kWidth = 30;
        const std::size_t filled = kWidth * n / count;
        std::fprintf(stderr, "\r%s [%s%s] %zu/%zu images  %.0f frames/s ", progress_label,
                     std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), n, count,
                     elapsed > 0.0 ? double(n) / elapsed : 0.0);
        if (!last) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      std::fprintf(stderr, "\n");
    });
  }
  work(0);
  for (std::thread& t : pool) t.join();
  if (bar.joinable()) bar.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace liespline::cli

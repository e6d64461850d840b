#include "backend.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace uuv::driver {
namespace {

class LogBackend final : public ThrusterBackend {
 public:
  LogBackend(const std::string& path, std::shared_ptr<spdlog::logger> log) : log_(std::move(log)) {
    if (path.empty()) return;
    f_ = std::fopen(path.c_str(), "w");
    if (f_ == nullptr) {
      throw std::runtime_error("--output " + path + ": " + std::strerror(errno));
    }
    std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
    std::fputs("t_ns,commanded_n,applied_n,armed,neutral,saturated,mode,command_seq\n", f_);
  }
  ~LogBackend() override { close(); }

  const char* name() const override { return "log"; }

  void write(const ThrusterOutput& o) override {
    if (f_ != nullptr) {
      // t_ns is the WALL clock when the output was written (o.t_ns is the contract's monotonic
      // clock): the column lines up with DDS source stamps and the other services' logs.
      const long long wall_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count();
      std::fprintf(f_, "%lld,%.17g,%.17g,%d,%d,%d,%s,%llu\n", wall_ns, o.commanded_heave_force_n,
                   o.applied_heave_force_n, o.armed ? 1 : 0, o.neutral ? 1 : 0, o.saturated ? 1 : 0,
                   vehicle::to_string(o.mode), static_cast<unsigned long long>(o.command_seq));
    } else {
      log_->debug(
          "thrust {:.3f} N (commanded {:.3f} N) mode {} armed {} neutral {} saturated {} "
          "command {}",
          o.applied_heave_force_n, o.commanded_heave_force_n, vehicle::to_string(o.mode), o.armed,
          o.neutral, o.saturated, o.command_seq);
    }
  }

  void close() override {
    if (f_ != nullptr) {
      std::fclose(f_);
      f_ = nullptr;
    }
  }

 private:
  std::shared_ptr<spdlog::logger> log_;
  std::FILE* f_ = nullptr;
};

}  // namespace

std::unique_ptr<ThrusterBackend> make_log_backend(const std::string& csv_path,
                                                  std::shared_ptr<spdlog::logger> log) {
  return std::make_unique<LogBackend>(csv_path, std::move(log));
}

}  // namespace uuv::driver

#include "clients/cli/progress_bar.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace asbuilt::cli {
namespace {

constexpr int kBarWidth = 24;
// Below this the rate is mostly start-up noise (connection, first fsync).
constexpr double kMinSecondsForRate = 0.25;

}  // namespace

std::string FormatBytes(uint64_t bytes) {
  if (bytes < 1000) return fmt::format("{} B", bytes);
  const char* units[] = {"kB", "MB", "GB", "TB", "PB"};
  double value = static_cast<double>(bytes) / 1000.0;
  int unit = 0;
  while (value >= 999.95 && unit < 4) {
    value /= 1000.0;
    ++unit;
  }
  // Three significant digits: 4.56, 12.3, 456.
  const int decimals = value < 9.995 ? 2 : value < 99.95 ? 1 : 0;
  return fmt::format("{:.{}f} {}", value, decimals, units[unit]);
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto total = static_cast<uint64_t>(std::llround(seconds));
  const uint64_t hours = total / 3600;
  const uint64_t minutes = (total / 60) % 60;
  const uint64_t secs = total % 60;
  if (hours > 0) return fmt::format("{}:{:02}:{:02}", hours, minutes, secs);
  return fmt::format("{}:{:02}", minutes, secs);
}

std::string FormatBar(double fraction, int width) {
  if (!std::isfinite(fraction)) fraction = 0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::floor(fraction * width));
  std::string bar;
  bar.reserve(static_cast<size_t>(width) + 2);
  bar += '[';
  bar.append(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(width - filled), '-');
  bar += ']';
  return bar;
}

std::string FormatTransferLine(std::string_view label, uint64_t done, uint64_t total, uint64_t baseline,
                               double elapsed_seconds) {
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  std::string line = fmt::format("{} {} {:3.0f}%  {} / {}", label, FormatBar(fraction, kBarWidth),
                                 std::floor(std::clamp(fraction, 0.0, 1.0) * 100.0), FormatBytes(done),
                                 FormatBytes(total));
  const uint64_t moved = done > baseline ? done - baseline : 0;
  const bool complete = done >= total;
  if (elapsed_seconds >= kMinSecondsForRate && moved > 0) {
    const double rate = static_cast<double>(moved) / elapsed_seconds;  // bytes per second
    line += fmt::format("  {:.2f} MB/s", rate / 1e6);
    if (!complete) line += fmt::format("  ETA {}", FormatDuration(static_cast<double>(total - done) / rate));
  } else if (!complete) {
    line += "  ETA --:--";
  }
  return line;
}

std::string FormatJobLine(std::string_view state, std::string_view stage, double fraction, double elapsed_seconds) {
  if (!std::isfinite(fraction)) fraction = 0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  std::string line = fmt::format("{} {:3.0f}%  {}", FormatBar(fraction, kBarWidth), std::floor(fraction * 100.0), state);
  if (!stage.empty()) line += fmt::format(": {}", stage);
  line += fmt::format("  {}", FormatDuration(elapsed_seconds));
  return line;
}

bool ProgressEnabled(ProgressMode mode) {
  if (mode != ProgressMode::kAuto) return mode == ProgressMode::kAlways;
  const char* term = std::getenv("TERM");
  if (term && std::strcmp(term, "dumb") == 0) return false;
  return ::isatty(STDERR_FILENO) == 1;
}

void ProgressLine::Show(const std::string& line, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && visible_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  // \x1b[K clears what a longer previous line left on the right.
  std::fputs("\r", out_);
  std::fputs(line.c_str(), out_);
  std::fputs("\x1b[K", out_);
  std::fflush(out_);
  visible_ = true;
}

void ProgressLine::Clear() {
  if (!enabled_ || !visible_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  visible_ = false;
}

void ProgressLine::Finish(const std::string& line) {
  if (!enabled_) return;
  std::fputs("\r", out_);
  std::fputs(line.c_str(), out_);
  std::fputs("\x1b[K\n", out_);
  std::fflush(out_);
  visible_ = false;
}

}  // namespace asbuilt::cli

// Progress lines on stderr: uploads and downloads (bytes, MB/s, ETA) and
// jobs (stage, fraction). The text is a pure function of the numbers, so it
// is tested without a terminal or a clock; ProgressLine only redraws it.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace asbuilt::cli {

// "812 B", "12.3 kB", "4.56 MB", "1.23 GB" (decimal units, as MB/s).
std::string FormatBytes(uint64_t bytes);
// "0:05", "1:05", "1:02:03"; "--:--" for a negative or non-finite value.
std::string FormatDuration(double seconds);
// "[#########-----------]" of `width` cells inside the brackets; fraction is clamped to [0, 1].
std::string FormatBar(double fraction, int width);

// "upload [#####---------]  45%  12.3 MB / 27.0 MB  8.10 MB/s  ETA 0:02".
// `done` counts all bytes of the file; `baseline` the ones already there when
// this run started (a resumed upload), which count toward the percentage but
// not toward the rate. The rate and ETA are omitted until some time passed,
// the ETA also once the transfer is complete.
std::string FormatTransferLine(std::string_view label, uint64_t done, uint64_t total, uint64_t baseline,
                               double elapsed_seconds);

// "[#####---------]  45%  normals  0:12" for a job at `fraction` of its work.
std::string FormatJobLine(std::string_view state, std::string_view stage, double fraction, double elapsed_seconds);

enum class ProgressMode { kAuto, kAlways, kNever };
// kAuto: only when stderr is a terminal (not a pipe, a file or TERM=dumb).
bool ProgressEnabled(ProgressMode mode);

// One line redrawn in place ("\r...\x1b[K"), at most ~10 times a second.
// Disabled lines print nothing, so callers need no checks of their own.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled, std::FILE* out = stderr) : enabled_(enabled), out_(out) {}
  ~ProgressLine() { Clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  // Redraws unless the last redraw was less than 100 ms ago (or `force`).
  void Show(const std::string& line, bool force = false);
  // Erases the line so that a message can be printed in its place.
  void Clear();
  // Draws `line` one last time and moves to the next line.
  void Finish(const std::string& line);

 private:
  bool enabled_;
  std::FILE* out_;
  bool visible_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace asbuilt::cli

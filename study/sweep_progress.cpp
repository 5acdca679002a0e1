#include "study/sweep_progress.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace shoal {

namespace {
std::string clock_text(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600) {
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    }
    return buf;
}
}  // namespace

SweepProgress::SweepProgress(long total, long already, bool terminal, std::FILE* out)
    : total_(total),
      already_(already),
      terminal_(terminal),
      out_(out),
      start_(std::chrono::steady_clock::now()) {
    next_line_ = already_;
}

void SweepProgress::update(long done, long failures) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!terminal_ && done < next_line_) return;
    draw(done, failures, false);
}

void SweepProgress::finish(long done, long failures) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (terminal_ || printed_ != done) draw(done, failures, true);
}

void SweepProgress::draw(long done, long failures, bool last) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const long ran = done - already_;
    const double rate = elapsed > 0 ? double(ran) / elapsed : 0.0;
    const double eta = rate > 0 ? double(total_ - done) / rate : NAN;
    const double fraction = total_ > 0 ? double(done) / double(total_) : 1.0;
    char tail[160];
    std::snprintf(tail, sizeof tail, "%ld/%ld  %.2f runs/s  ETA %s  failures %ld", done, total_,
                  rate, last ? "0:00" : clock_text(eta).c_str(), failures);
    if (terminal_) {
        constexpr int width = 30;
        const int filled = std::clamp(static_cast<int>(fraction * width), 0, width);
        std::fprintf(out_, "\r[%s%s] %3d %%  %s   ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '-').c_str(), static_cast<int>(fraction * 100.0),
                     tail);
        if (last) std::fputc('\n', out_);
    } else {
        std::fprintf(out_, "sweep: %3d %%  %s\n", static_cast<int>(fraction * 100.0), tail);
        printed_ = done;
        const long step = std::max(1L, total_ / 20);
        while (next_line_ <= done) next_line_ += step;
    }
    std::fflush(out_);
}

}  // namespace shoal

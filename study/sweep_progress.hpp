// The sweep's progress on stderr: done/total, runs/s, ETA and failures so far. On a terminal a
// bar redrawn in place; otherwise (a log file, a batch job) one line every 5 % of the points.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>

namespace shoal {

class SweepProgress {
  public:
    // total: points this sweep covers; already: of them done before (--resume).
    SweepProgress(long total, long already, bool terminal, std::FILE* out = stderr);
    void update(long done, long failures);  // thread-safe; done includes `already`
    void finish(long done, long failures);

  private:
    void draw(long done, long failures, bool last);
    long total_, already_;
    bool terminal_;
    std::FILE* out_;
    std::chrono::steady_clock::time_point start_;
    long next_line_ = 0;  // the next done count that prints a line (not a terminal)
    long printed_ = -1;   // the done count of the last line printed
    std::mutex mutex_;
};

}  // namespace shoal

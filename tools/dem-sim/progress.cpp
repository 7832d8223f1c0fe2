#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

Progress::Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::update(const std::string& phase, std::int64_t done, std::int64_t total) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (phase != phase_) {
        finish();
        phase_ = phase;
        start_ = now;
        start_done_ = done;
        last_decile_ = -1;
    }
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
    if (tty_) {
        if (drawn_ && now - last_draw_ < std::chrono::milliseconds(200) && done != total) return;
        last_draw_ = now;
        drawn_ = true;
        if (total > 0) {
            const double f = static_cast<double>(done) / static_cast<double>(total);
            const int width = 30;
            const int filled = static_cast<int>(f * width);
            const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
            std::fprintf(stderr, "\r%-6s [%.*s%*s] %5.1f%%  %.3g steps/s  ETA %.0f s ",
                         phase.c_str(), filled, "==============================", width - filled,
                         "", 100.0 * f, rate, eta);
        } else {
            std::fprintf(stderr, "\r%-6s step %lld  %.3g steps/s ", phase.c_str(),
                         static_cast<long long>(done), rate);
        }
        std::fflush(stderr);
        return;
    }
    if (total > 0) {
        const int decile = static_cast<int>(10 * done / total);
        if (decile == last_decile_) return;
        last_decile_ = decile;
        std::fprintf(stderr, "%s: %lld/%lld steps (%d%%), %.3g steps/s\n", phase.c_str(),
                     static_cast<long long>(done), static_cast<long long>(total), 10 * decile,
                     rate);
    } else if (done % 10000 == 0) {
        std::fprintf(stderr, "%s: step %lld, %.3g steps/s\n", phase.c_str(),
                     static_cast<long long>(done), rate);
    }
}

void Progress::finish() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
}

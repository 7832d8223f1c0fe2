#pragma once
// Progress on stderr: a redrawn bar with rate and ETA on a terminal, a plain line every 10 % when
// the output is a file or a pipe (batch jobs, CI logs).
#include <chrono>
#include <cstdint>
#include <string>

class Progress {
public:
    explicit Progress(bool quiet);
    void update(const std::string& phase, std::int64_t done, std::int64_t total);
    void finish();

private:
    bool quiet_;
    bool tty_;
    std::string phase_;
    std::chrono::steady_clock::time_point start_;
    std::int64_t start_done_ = 0;
    int last_decile_ = -1;
    std::chrono::steady_clock::time_point last_draw_;
    bool drawn_ = false;
};

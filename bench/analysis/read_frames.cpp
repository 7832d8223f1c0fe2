// dem-bench-read-frames: the floor the analysis tools stand on. Opens a run file with the
// project's own reader and calls dem::RunFileReader::readFrame(k, frame), into one Frame as the
// tools' passes do, for every frame k in [first, last) (all frames by default) and nothing else:
// the HDF5 reads, the checksums and the checks of `frame`, without any analysis. Prints one line:
//   frames F particles N pairs P seconds S
// (S: wall seconds of the frame loop alone, the file already open; P: pairs summed over the frames,
// so that the reads cannot be optimised away.)
//
// Usage: dem-bench-read-frames RUN_FILE [first] [last]
#include "libdem/format/run_file_reader.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
    if (argc < 2 || argc > 4) {
        std::fprintf(stderr, "usage: dem-bench-read-frames RUN_FILE [first] [last]\n");
        return 2;
    }
    try {
        const dem::RunFileReader file(argv[1]);
        std::size_t first = argc > 2 ? std::stoul(argv[2]) : 0;
        std::size_t last = argc > 3 ? std::stoul(argv[3]) : file.frameCount();
        if (last > file.frameCount()) last = file.frameCount();
        if (first > last) first = last;
        std::size_t particles = 0, pairs = 0;
        const auto t0 = std::chrono::steady_clock::now();
        dem::Frame fr; // one storage for every frame, as the tools' passes read them
        for (std::size_t k = first; k < last; ++k) {
            file.readFrame(k, fr);
            particles = fr.particles.size();
            if (fr.pairs) pairs += fr.pairs->size();
        }
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("frames %zu particles %zu pairs %zu seconds %.6f\n", last - first, particles,
                    pairs, s);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "dem-bench-read-frames: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

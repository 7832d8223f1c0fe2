#include "libdem/format/run_file.hpp"
#include "libdem/protocol/run_protocol.hpp"
#include "libdem/protocol/state_exchange.hpp"

#include <cstring>
#include <sstream>

namespace dem {

std::vector<VerifiedSegment> verifyRun(const std::string& path) {
    RunFileReader file(path);
    std::vector<VerifiedSegment> out;
    if (file.checkpointCount() == 0) return out;
    Checkpoint from = file.checkpoint(0);
    for (std::size_t k = 0; k + 1 < file.checkpointCount(); ++k) {
        Checkpoint to = file.checkpoint(k + 1);
        VerifiedSegment seg{k, k + 1, from.step, to.step, false, {}};
        // The segment ran with the parameters and box reference stored at its end.
        LeesEdwardsBox box = to.box;
        box.setStep(from.step);
        Simulation sim = restore(from, to.parameters, box);
        if (!samePhysics(to.parameters, from.parameters)) sim.setup(false);
        sim.advance(to.step - sim.stepCount());
        const Particles& a = sim.particles();
        const Particles& b = to.particles;
        auto compare = [&](const char* name, const std::vector<double>& x,
                           const std::vector<double>& y) {
            if (!seg.difference.empty()) return;
            for (std::size_t i = 0; i < x.size(); ++i)
                if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0) {
                    std::ostringstream m;
                    m.precision(17);
                    m << name << " of particle id " << a.id[i] << ": replay " << x[i] << ", stored "
                      << y[i];
                    seg.difference = m.str();
                    return;
                }
        };
        compare("x", a.x, b.x);
        compare("y", a.y, b.y);
        compare("vx", a.vx, b.vx);
        compare("vy", a.vy, b.vy);
        compare("omega", a.omega, b.omega);
        compare("fx", a.fx, b.fx);
        compare("fy", a.fy, b.fy);
        compare("torque", a.torque, b.torque);
        if (seg.difference.empty()) {
            const std::vector<ContactRecord> h = sim.exportHistory();
            if (h.size() != to.contacts.size()) {
                seg.difference = "contact count: replay " + std::to_string(h.size()) + ", stored " +
                                 std::to_string(to.contacts.size());
            } else {
                for (std::size_t q = 0; q < h.size(); ++q)
                    if (h[q].id_i != to.contacts[q].id_i || h[q].id_j != to.contacts[q].id_j ||
                        std::memcmp(&h[q].sx, &to.contacts[q].sx, sizeof(double)) != 0 ||
                        std::memcmp(&h[q].sy, &to.contacts[q].sy, sizeof(double)) != 0) {
                        seg.difference = "tangential spring of pair (" + std::to_string(h[q].id_i) +
                                         ", " + std::to_string(h[q].id_j) + ")";
                        break;
                    }
            }
        }
        seg.identical = seg.difference.empty();
        if (!seg.identical && !(from.neighbor_list && !from.neighbor_list->sheared_ref_x.empty()))
            seg.difference += " (checkpoint " + std::to_string(k) +
                              " holds no complete neighbour-list record, as in files of schema "
                              "1.0 and 1.1: the replay built a fresh list, which agrees to "
                              "round-off only)";
        out.push_back(seg);
        from = std::move(to);
    }
    return out;
}

} // namespace dem

#include "libdem/protocol/state_exchange.hpp"

namespace dem {

SimulationSettings settingsOf(const RunParameters& params) {
    SimulationSettings settings;
    settings.skin = params.skin;
    settings.profile_bins = params.profile_bins;
    settings.max_overlap_fraction = params.overlap_guard;
    return settings;
}

Frame frameOf(const Simulation& sim) {
    const LeesEdwardsBox& box = sim.box();
    Frame f;
    f.step = box.step();
    f.time = static_cast<double>(f.step) * box.dt();
    f.xlo = box.xlo();
    f.ylo = box.ylo();
    f.lx = box.lx();
    f.ly = box.ly();
    f.offset = box.offset();
    f.shear_velocity = box.shearVelocity();
    f.particles = sim.particles();
    f.pressure = sim.particlePressure();
    f.pairs = sim.pairs();
    return f;
}

Checkpoint checkpointOf(const Simulation& sim, const RunParameters& params) {
    const LeesEdwardsBox& box = sim.box();
    Checkpoint c;
    c.step = box.step();
    c.time = static_cast<double>(c.step) * box.dt();
    c.strain = box.strain();
    c.particles = sim.particles();
    c.box = box;
    c.contacts = sim.exportHistory();
    c.neighbor_list = sim.neighborListRecord();
    c.parameters = params;
    return c;
}

Simulation restore(const Checkpoint& cp, const RunParameters& params, const LeesEdwardsBox& box) {
    Simulation sim(cp.particles, box, params.contact, settingsOf(params));
    if (cp.neighbor_list) sim.restoreNeighborList(*cp.neighbor_list);
    if (sim.forceField().needsHistory()) sim.importHistory(cp.contacts);
    return sim;
}

} // namespace dem

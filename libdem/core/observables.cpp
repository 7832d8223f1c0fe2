#include "libdem/core/observables.hpp"

namespace dem {

const std::vector<std::string>& observableNames() {
    static const std::vector<std::string> names = {"strain",
                                                   "shear_stress",
                                                   "shear_stress_repulsive",
                                                   "shear_stress_attractive",
                                                   "shear_stress_dissipative",
                                                   "shear_stress_tangential",
                                                   "shear_stress_kinetic",
                                                   "pressure",
                                                   "pressure_repulsive",
                                                   "pressure_attractive",
                                                   "pressure_dissipative",
                                                   "pressure_tangential",
                                                   "pressure_kinetic",
                                                   "normal_stress_difference",
                                                   "coordination",
                                                   "torque_rms",
                                                   "mean_spin_ratio",
                                                   "torque_sign_correlation",
                                                   "kinetic_energy",
                                                   "fluctuating_kinetic_energy",
                                                   "rotational_energy",
                                                   "max_overlap"};
    return names;
}

std::vector<double> flatten(const Observables& o) {
    std::vector<double> v = {o.strain, o.total.xy};
    for (const auto& s : o.part)
        v.push_back(s.xy);
    v.push_back(o.kinetic.xy);
    v.push_back(o.total.pressure());
    for (const auto& s : o.part)
        v.push_back(s.pressure());
    v.push_back(o.kinetic.pressure());
    v.push_back(o.total.xx - o.total.yy);
    v.insert(v.end(),
             {o.coordination, o.torque_rms, o.mean_spin_ratio, o.torque_sign_correlation,
              o.kinetic_energy, o.fluctuating_kinetic_energy, o.rotational_energy, o.max_overlap});
    return v;
}

} // namespace dem

// The preparation protocol's parts that need no relaxation: the box for a packing fraction, a
// placement without forces, impossible parameters (the relaxation itself is guarded in
// tests/integration/preparation_test.cpp).
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

// Guards: the box side gives the requested packing fraction for the 50:50 mixture.
TEST(UnitPreparation, BoxLengthGivesPackingFraction) {
    const double l = dem::boxLengthFor(1000, 0.8, 1.4);
    const double area = 500 * std::numbers::pi / 4 * (1.0 + 1.96);
    EXPECT_NEAR(area / (l * l), 0.8, 1e-14);
    const dem::Particles p = dem::placeRandomly(1000, l, 1.4, 3);
    double covered = 0.0;
    for (double r : p.radius)
        covered += std::numbers::pi * r * r;
    EXPECT_NEAR(covered / (l * l), 0.8, 1e-12);
    EXPECT_EQ(p.type.front(), 1);
    EXPECT_EQ(p.type.back(), 2);
    EXPECT_DOUBLE_EQ(p.mass.back(), 1.96); // m_L = 1.96 m0
}

// Guards: a placement with no overlap at all is relaxed at once (zero kinetic energy).
TEST(UnitPreparation, DilutePlacementWithoutForcesIsRelaxedAtOnce) {
    dem::PreparationSettings s;
    s.n = 4;
    s.phi = 0.01;
    const dem::PreparedState st = dem::prepare(s, {});
    EXPECT_EQ(st.kinetic_energy_per_particle, 0.0);
    EXPECT_EQ(st.relaxation_steps, 1);
}

// Guards: impossible parameters are rejected with the key named.
TEST(UnitPreparation, RejectsImpossibleParameters) {
    dem::PreparationSettings s;
    s.phi = 1.2;
    try {
        dem::prepare(s, {});
        FAIL() << "phi = 1.2 accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("phi"), std::string::npos);
    }
    s.phi = 0.8;
    s.n = 1;
    try {
        dem::prepare(s, {});
        FAIL() << "N = 1 accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("N = 1"), std::string::npos) << e.what();
    }
}

} // namespace

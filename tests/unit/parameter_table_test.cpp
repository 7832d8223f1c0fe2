// The one parameter table: defaults come from it as written, values parse strictly, stored text
// round-trips every value bit for bit, and the change rules are the table's.
#include "libdem/core/run_parameters.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

namespace {

TEST(UnitParameterTable, KeysAreUniqueAndDefaultsParseAsTheirType) {
    std::set<std::string> names;
    for (const dem::ParameterSpec& spec : dem::parameterTable()) {
        EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
        EXPECT_NO_THROW((void)dem::parseValue(spec, spec.default_text)) << spec.name;
        EXPECT_NE(std::strlen(spec.meaning), 0u) << spec.name;
        EXPECT_NE(std::strlen(spec.unit), 0u) << spec.name;
    }
}

// The defaults a run gets are the table's texts, read once: the struct holds no second copy.
TEST(UnitParameterTable, ARunStartsFromTheTableDefaults) {
    const dem::RunParameters p;
    for (const dem::ParameterSpec& spec : dem::parameterTable())
        EXPECT_EQ(spec.get(p), dem::parseValue(spec, spec.default_text)) << spec.name;
    EXPECT_EQ(p.phi, 0.80);
    EXPECT_EQ(p.dt, 2.5e-3);
    EXPECT_EQ(p.out, "run.h5");
}

TEST(UnitParameterTable, ValuesParseStrictly) {
    const dem::ParameterSpec& phi = dem::parameterSpec("phi");
    const dem::ParameterSpec& n = dem::parameterSpec("N");
    EXPECT_EQ(dem::parseValue(phi, "0.8"), dem::ParameterValue(0.8));
    EXPECT_EQ(dem::parseValue(n, "64"), dem::ParameterValue(std::int64_t{64}));
    EXPECT_THROW((void)dem::parseValue(phi, "0.8x"), std::invalid_argument);
    EXPECT_THROW((void)dem::parseValue(phi, "abc"), std::invalid_argument);
    EXPECT_THROW((void)dem::parseValue(n, "64.5"), std::invalid_argument);
    EXPECT_THROW((void)dem::parameterSpec("wobble"), std::invalid_argument);
    try {
        (void)dem::parseValue(phi, "abc");
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("phi"), std::string::npos);
    }
}

// Guards the stored text (checkpoints' parameters): every stored key, at a value that needs all
// 17 digits, comes back with the same bits through the scene-file parser.
TEST(UnitParameterTable, StoredTextRoundTripsEveryValueBitForBit) {
    dem::RunParameters p;
    double bump = 0.1;
    for (const dem::ParameterSpec& spec : dem::parameterTable()) {
        if (spec.scope != dem::KeyScope::Stored) continue;
        if (spec.type == 1) spec.set(p, dem::ParameterValue(1.0 / 3.0 + (bump += 0.1)));
        if (spec.type == 0) spec.set(p, dem::ParameterValue(std::int64_t{12345}));
        if (spec.type == 2) spec.set(p, dem::ParameterValue(std::string("state with spaces.data")));
    }
    const dem::RunParameters back = dem::parametersFromText(dem::parametersToText(p));
    for (const dem::ParameterSpec& spec : dem::parameterTable()) {
        if (spec.scope == dem::KeyScope::Stored) {
            EXPECT_EQ(spec.get(back), spec.get(p)) << spec.name;
        }
    }
    EXPECT_THROW((void)dem::parametersFromText("wobble = 3\n"), std::invalid_argument);
    EXPECT_THROW((void)dem::parametersFromText("phi = zz\n"), std::invalid_argument);
}

TEST(UnitParameterTable, ChangeRulesAreTheTables) {
    EXPECT_EQ(dem::changeRule("shear-rate"), dem::ChangeRule::Recorded);
    EXPECT_EQ(dem::changeRule("attraction"), dem::ChangeRule::Recorded);
    EXPECT_EQ(dem::changeRule("N"), dem::ChangeRule::Fixed);
    EXPECT_EQ(dem::changeRule("dt"), dem::ChangeRule::Fixed);
    EXPECT_EQ(dem::changeRule("strain"), dem::ChangeRule::Free);
    dem::RunParameters a, b;
    b.strain = 20.0;
    b.threads = 2;
    EXPECT_TRUE(dem::samePhysics(a, b));
    b.contact.mu = 0.5;
    EXPECT_FALSE(dem::samePhysics(a, b));
}

TEST(UnitParameterTable, TheMarkdownTableHasARowPerKey) {
    const std::string md = dem::parameterTableMarkdown();
    for (const dem::ParameterSpec& spec : dem::parameterTable())
        EXPECT_NE(md.find("| `" + std::string(spec.name) + "` |"), std::string::npos) << spec.name;
    EXPECT_NE(md.find("| `phi` | `0.80` | - |"), std::string::npos);
}

} // namespace

#include "libdem/format/run_file_reader.hpp"

#include "libdem/format/layout.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

namespace dem {
using namespace layout;
namespace {

/// Two disks at one point cannot be a state of the model; it is what a zeroed block (whose
/// Fletcher-32 checksum is zero too, so HDF5 accepts it) reads back as. Linear time: an
/// open-addressing table of storage indices keyed by the position's bits (`slots`, the caller's
/// buffer, reused from frame to frame), -0 taken as +0 so that exactly equal positions collide.
void requireDistinctPositions(const Particles& p, const std::string& path, const std::string& where,
                              std::vector<std::uint32_t>& slots) {
    const std::size_t n = p.size();
    if (n < 2) return;
    constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
    std::size_t capacity = 1;
    while (capacity < 2 * n)
        capacity <<= 1;
    slots.assign(capacity, kEmpty);
    for (std::size_t i = 0; i < n; ++i) {
        const auto hx = std::bit_cast<std::uint64_t>(p.x[i] + 0.0);
        const auto hy = std::bit_cast<std::uint64_t>(p.y[i] + 0.0);
        std::uint64_t h = hx * 0x9E3779B97F4A7C15ULL ^ (hy + 0x632BE59BD9B4E019ULL + (hx << 6));
        h ^= h >> 31;
        h *= 0xBF58476D1CE4E5B9ULL;
        h ^= h >> 29;
        for (std::size_t slot = h & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
            const std::uint32_t j = slots[slot];
            if (j == kEmpty) {
                slots[slot] = static_cast<std::uint32_t>(i);
                break;
            }
            if (p.x[j] == p.x[i] && p.y[j] == p.y[i])
                throw h5::H5Error(path + ": " + where + ": particles id " +
                                  std::to_string(p.id[j]) + " and " + std::to_string(p.id[i]) +
                                  " are at the same position (damaged file?)");
        }
    }
}

/// What every stored particle set must satisfy; a violation means a damaged file.
void validateParticles(const Particles& p, const std::string& path, const std::string& where,
                       std::vector<std::uint32_t>& slots) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        auto bad = [&](const std::string& what) {
            throw h5::H5Error(path + ": " + where + ": particle " + std::to_string(i) + " (id " +
                              std::to_string(p.id[i]) + ") has " + what + " (damaged file?)");
        };
        if (p.id[i] < 1 || (i > 0 && p.id[i] <= p.id[i - 1])) bad("an id out of order or below 1");
        if (!(p.radius[i] > 0.0) || !std::isfinite(p.radius[i])) bad("a non-positive diameter");
        if (!(p.mass[i] > 0.0) || !std::isfinite(p.mass[i])) bad("a non-positive mass");
        if (!std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i] + p.fx[i] + p.fy[i] +
                           p.torque[i]))
            bad("a non-finite position, velocity, spin, force or torque");
    }
    requireDistinctPositions(p, path, where, slots);
}

/// The time-independent particle data (id, species, diameter, mass), sized for a frame or
/// checkpoint.
Particles readStaticParticles(hid_t f, const std::string& g, const std::string& path) {
    const std::vector<std::int64_t> ids = h5::readInts(f, g + "/id");
    const std::vector<std::int64_t> species = h5::readInts(f, g + "/species");
    const std::vector<double> diameter = h5::readDoubles(f, g + "/diameter");
    const std::vector<double> mass = h5::readDoubles(f, g + "/mass");
    const std::size_t n = ids.size();
    if (species.size() != n || diameter.size() != n || mass.size() != n)
        throw h5::H5Error(path + ": id, species, diameter and mass have different lengths");
    Particles p;
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        p.id[i] = ids[i];
        p.type[i] = static_cast<int>(species[i]);
        p.radius[i] = 0.5 * diameter[i];
        p.mass[i] = mass[i];
    }
    return p;
}

} // namespace

RunFileReader::RunFileReader(const std::string& path)
    : path_(path), file_(h5::openFile(path, false)) {
    const hid_t f = file_.id();
    if (!h5::exists(f, "h5md")) throw h5::H5Error(path + ": not an H5MD file (no /h5md group)");
    if (!h5::exists(f, "h5md/modules/dem2d"))
        throw h5::H5Error(path + ": H5MD file not written by dem2d (no /h5md/modules/dem2d)");
    h5::Handle mod = h5::openGroup(f, "h5md/modules/dem2d");
    std::vector<int> v = h5::readIntVectorAttribute(mod.id(), "version");
    if (v.size() != 2) throw h5::H5Error(path + ": schema version must be [major, minor]");
    version_ = {v[0], v[1]};
    if (version_.major != kSchemaMajor)
        throw h5::H5Error(path + ": schema version " + std::to_string(v[0]) + "." +
                          std::to_string(v[1]) + " is not readable by this dem2d (schema " +
                          std::to_string(kSchemaMajor) + "." + std::to_string(kSchemaMinor) +
                          "): major versions differ");
    // A file whose preparation was checkpointed before it finished (1.4) has no run yet: no
    // frames, no checkpoints. Any other file has both tables, however empty.
    preparing_ = h5::exists(f, kPreparationGroup) && !h5::exists(f, kParticleGroup);
    if (!preparing_) {
        frame_steps_ = h5::readInts(f, kFrameStep);
        checkpoint_steps_ = h5::readInts(f, "/checkpoints/step");
    }
    has_pairs_ = !preparing_ && h5::exists(f, kPairGroup);
    if (h5::exists(f, kPreparationGroup))
        preparation_steps_ = h5::readInts(f, std::string(kPreparationGroup) + "/checkpoints/step");
}

Checkpoint RunFileReader::checkpoint(std::size_t k) const {
    return readCheckpoint("/checkpoints/", kParticleGroup, checkpoint_steps_, k, "checkpoint");
}

Checkpoint RunFileReader::preparationCheckpoint(std::size_t k) const {
    return readCheckpoint(std::string(kPreparationGroup) + "/checkpoints/", kPreparationGroup,
                          preparation_steps_, k, "preparation checkpoint");
}

Checkpoint RunFileReader::readCheckpoint(const std::string& cp, const std::string& g,
                                         const std::vector<std::int64_t>& steps, std::size_t k,
                                         const std::string& what) const {
    if (k >= steps.size())
        throw std::out_of_range(path_ + ": " + what + " " + std::to_string(k) +
                                " does not exist (file has " + std::to_string(steps.size()) + ")");
    const hid_t f = file_.id();
    Checkpoint c;
    c.step = steps[k];
    c.time = h5::readDoubleRows(f, cp + "time", k, 1).at(0);
    c.strain = h5::readDoubleRows(f, cp + "strain", k, 1).at(0);
    c.particles = readStaticParticles(f, g, path_);
    const std::size_t n = c.particles.size();
    const std::vector<double> state = h5::readDoubleRows(f, cp + "state", k, 1);
    if (state.size() != n * kStateColumns)
        throw h5::H5Error(path_ + ": checkpoint state has " + std::to_string(state.size()) +
                          " values, expected " + std::to_string(n * kStateColumns));
    Particles& p = c.particles;
    for (std::size_t i = 0; i < n; ++i) {
        const double* row = &state[i * kStateColumns];
        p.x[i] = row[0];
        p.y[i] = row[1];
        p.vx[i] = row[2];
        p.vy[i] = row[3];
        p.omega[i] = row[4];
        p.fx[i] = row[5];
        p.fy[i] = row[6];
        p.torque[i] = row[7];
    }
    std::vector<std::uint32_t> slots;
    validateParticles(p, path_, what + " " + std::to_string(k), slots);
    const std::vector<double> b = h5::readDoubleRows(f, cp + "box", k, 1);
    if (b.size() != kBoxColumns) throw h5::H5Error(path_ + ": checkpoint box must have 8 columns");
    for (double v : b)
        if (!std::isfinite(v))
            throw h5::H5Error(path_ + ": " + what + " " + std::to_string(k) +
                              " has a non-finite box (damaged file?)");
    if (!(b[0] > 0.0 && b[1] > 0.0 && b[5] > 0.0))
        throw h5::H5Error(path_ + ": " + what + " " + std::to_string(k) +
                          " has a non-positive box or time step (damaged file?)");
    c.box = LeesEdwardsBox(b[0], b[1], b[4], b[5]);
    c.box.setOrigin(b[2], b[3]);
    c.box.setReference(h5::readIntRows(f, cp + "box_reference_step", k, 1).at(0), b[6], b[7]);
    c.box.setStep(c.step);
    const std::int64_t first = h5::readIntRows(f, cp + "contact_first", k, 1).at(0);
    const std::int64_t count = h5::readIntRows(f, cp + "contact_count", k, 1).at(0);
    if (first < 0 || count < 0)
        throw h5::H5Error(path_ + ": " + what + " " + std::to_string(k) +
                          " has a negative contact range");
    const std::vector<std::int64_t> pair_ids = h5::readIntRows(f, cp + "contact_ids", first, count);
    const std::vector<double> springs = h5::readDoubleRows(f, cp + "contact_springs", first, count);
    c.contacts.resize(static_cast<std::size_t>(count));
    for (std::size_t q = 0; q < c.contacts.size(); ++q)
        c.contacts[q] = {pair_ids[2 * q], pair_ids[2 * q + 1], springs[2 * q], springs[2 * q + 1]};
    if (h5::dimensions(h5::openDataset(f, cp + "parameters").id()).at(0) <= k)
        throw h5::H5Error(path_ + ": " + what + " " + std::to_string(k) + " has no parameters");
    try {
        c.parameters = parametersFromText(h5::readStringRow(f, cp + "parameters", k));
    } catch (const std::exception& e) {
        throw h5::H5Error(path_ + ": " + what + " " + std::to_string(k) +
                          " parameters: " + e.what());
    }
    if (h5::exists(f, cp + "list_build_step")) {
        const std::int64_t build_step = h5::readIntRows(f, cp + "list_build_step", k, 1).at(0);
        {
            const std::string where = path_ + ": " + what + " " + std::to_string(k);
            if (build_step < 0 || build_step > c.step)
                throw h5::H5Error(where + " has a neighbour list built at step " +
                                  std::to_string(build_step) + " (damaged file?)");
            const std::vector<double> lb = h5::readDoubleRows(f, cp + "list_build_box", k, 1);
            const std::vector<double> lp = h5::readDoubleRows(f, cp + "list_positions", k, 1);
            if (lb.size() != 2 || lp.size() != 4 * n)
                throw h5::H5Error(where + ": neighbour-list record has the wrong shape");
            for (double v : lb)
                if (!std::isfinite(v))
                    throw h5::H5Error(where + " has a non-finite neighbour-list box (damaged?)");
            for (double v : lp)
                if (!std::isfinite(v))
                    throw h5::H5Error(where +
                                      " has non-finite neighbour-list positions (damaged?)");
            NeighborListRecord r;
            r.step = build_step;
            r.offset = lb[0];
            r.strain = lb[1];
            r.x.resize(n);
            r.y.resize(n);
            r.ref_x.resize(n);
            r.ref_y.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                r.x[i] = lp[4 * i];
                r.y[i] = lp[4 * i + 1];
                r.ref_x[i] = lp[4 * i + 2];
                r.ref_y[i] = lp[4 * i + 3];
            }
            if (h5::exists(f, cp + "list_sheared_reference_x")) {
                r.sheared_ref_x = h5::readDoubleRows(f, cp + "list_sheared_reference_x", k, 1);
                if (r.sheared_ref_x.size() != n)
                    throw h5::H5Error(where + ": sheared-frame references have the wrong shape");
                for (double v : r.sheared_ref_x)
                    if (!std::isfinite(v))
                        throw h5::H5Error(where +
                                          " has non-finite sheared-frame references (damaged?)");
            }
            if (h5::exists(f, cp + "list_skin")) {
                r.skin = h5::readDoubleRows(f, cp + "list_skin", k, 1).at(0);
                if (!(r.skin > 0.0) || !std::isfinite(r.skin))
                    throw h5::H5Error(where + " has a neighbour-list skin of " +
                                      std::to_string(r.skin) + " (damaged file?)");
            }
            c.neighbor_list = std::move(r);
        }
    }
    c.frames = h5::readIntRows(f, cp + "frames", k, 1).at(0);
    c.samples = h5::readIntRows(f, cp + "samples", k, 1).at(0);
    return c;
}

std::vector<Event> RunFileReader::events() const {
    const hid_t f = file_.id();
    const std::vector<std::int64_t> steps = h5::readInts(f, "/events/step");
    const std::vector<double> times = h5::readDoubles(f, "/events/time");
    const std::vector<std::string> wall = h5::readStrings(f, "/events/wall_clock");
    const std::vector<std::string> kind = h5::readStrings(f, "/events/kind");
    const std::vector<std::string> detail = h5::readStrings(f, "/events/detail");
    const std::size_t n = steps.size();
    if (times.size() != n || wall.size() != n || kind.size() != n || detail.size() != n)
        throw h5::H5Error(path_ + ": the event table's columns have different lengths");
    std::vector<Event> out(n);
    for (std::size_t k = 0; k < n; ++k)
        out[k] = {steps[k], times[k], wall[k], kind[k], detail[k]};
    return out;
}

Frame RunFileReader::frame(std::size_t k) const {
    Frame fr;
    readFrame(k, fr);
    return fr;
}

void RunFileReader::readFrame(std::size_t k, Frame& fr) const {
    if (k >= frame_steps_.size())
        throw std::out_of_range(path_ + ": frame " + std::to_string(k) +
                                " does not exist (file has " + std::to_string(frame_steps_.size()) +
                                ")");
    const hid_t f = file_.id();
    const std::string g = kParticleGroup;
    fr.step = frame_steps_[k];
    fr.time = h5::readDoubleRows(f, kFrameTime, k, 1).at(0);
    // The static data (ids, species, diameters, masses) of every frame are one dataset each: read
    // once per reader, not once per frame (a pass over 200 frames read them 200 times).
    if (!frame_static_) frame_static_ = readStaticParticles(f, kParticleGroup, path_);
    Particles& p = fr.particles;
    p.id = frame_static_->id;
    p.type = frame_static_->type;
    p.radius = frame_static_->radius;
    p.mass = frame_static_->mass;
    const std::size_t n = p.id.size();
    auto row = [&](const std::string& name, std::size_t width, std::vector<double>& into) {
        h5::readDoubleRowsInto(f, g + "/" + name + "/value", k, 1, into);
        if (into.size() != n * width)
            throw h5::H5Error(path_ + ": " + name + " has " + std::to_string(into.size()) +
                              " values in frame " + std::to_string(k) + ", expected " +
                              std::to_string(n * width));
    };
    row("position", 3, scratch_.position);
    row("velocity", 3, scratch_.velocity);
    row("force", 3, scratch_.force);
    row("omega", 1, p.omega);
    row("torque", 1, p.torque);
    row("pressure", 1, fr.pressure);
    for (std::vector<double>* v : {&p.x, &p.y, &p.vx, &p.vy, &p.fx, &p.fy})
        v->resize(n);
    const std::vector<double>&pos = scratch_.position, &vel = scratch_.velocity,
          &force = scratch_.force;
    for (std::size_t i = 0; i < n; ++i) {
        p.x[i] = pos[3 * i];
        p.y[i] = pos[3 * i + 1];
        p.vx[i] = vel[3 * i];
        p.vy[i] = vel[3 * i + 1];
        p.fx[i] = force[3 * i];
        p.fy[i] = force[3 * i + 1];
    }
    const std::vector<double> edges = h5::readDoubleRow(f, g + "/box/edges/value", k);
    if (edges.size() != 9) throw h5::H5Error(path_ + ": box/edges must be 3x3");
    validateParticles(p, path_, "frame " + std::to_string(k), scratch_.slots);
    for (double v : fr.pressure)
        if (!std::isfinite(v))
            throw h5::H5Error(path_ + ": frame " + std::to_string(k) +
                              " has a non-finite pressure (damaged file?)");
    for (double v : edges)
        if (!std::isfinite(v))
            throw h5::H5Error(path_ + ": frame " + std::to_string(k) +
                              " has a non-finite box (damaged file?)");
    fr.lx = edges[0];
    fr.ly = edges[4];
    fr.offset = h5::readDoubleRow(f, g + "/box/lees_edwards/offset/value", k).at(0);
    fr.shear_velocity = h5::readDoubleRow(f, g + "/box/lees_edwards/shear_velocity/value", k).at(0);
    h5::Handle box = h5::openGroup(f, g + "/box");
    fr.xlo = h5::readDoubleAttribute(box.id(), "origin_x");
    fr.ylo = h5::readDoubleAttribute(box.id(), "origin_y");
    if (has_pairs_) {
        if (!fr.pairs) fr.pairs.emplace();
        readPairs(k, p, *fr.pairs);
    } else {
        fr.pairs.reset();
    }
}

void RunFileReader::readPairs(std::size_t k, const Particles& p,
                              std::vector<FramePair>& out) const {
    const hid_t f = file_.id();
    const std::string g = std::string(kPairGroup) + "/";
    auto damaged = [&](const std::string& what) {
        return h5::H5Error(path_ + ": the pairs of frame " + std::to_string(k) + " " + what +
                           " (damaged file?)");
    };
    if (k >= h5::dimensions(h5::openDataset(f, g + "first").id()).at(0))
        throw damaged("are missing");
    const std::int64_t first = h5::readIntRows(f, g + "first", k, 1).at(0);
    const std::int64_t count = h5::readIntRows(f, g + "count", k, 1).at(0);
    const auto rows =
        static_cast<std::int64_t>(h5::dimensions(h5::openDataset(f, g + "ids").id()).at(0));
    if (first < 0 || count < 0 || first + count > rows)
        throw damaged("name rows " + std::to_string(first) + " + " + std::to_string(count) +
                      " of a table of " + std::to_string(rows));
    std::vector<std::int64_t>& ids = scratch_.pair_ids;
    std::vector<double>&normal = scratch_.pair_normal, &tangential = scratch_.pair_tangential;
    const auto from = static_cast<hsize_t>(first), many = static_cast<hsize_t>(count);
    h5::readIntRowsInto(f, g + "ids", from, many, ids);
    h5::readDoubleRowsInto(f, g + "normal", from, many, normal);
    h5::readDoubleRowsInto(f, g + "tangential", from, many, tangential);
    const auto m = static_cast<std::size_t>(count);
    if (ids.size() != 2 * m || normal.size() != 2 * m || tangential.size() != 2 * m)
        throw damaged("have tables of different shapes");
    const std::int64_t id_lo = p.size() ? p.id.front() : 0, id_hi = p.size() ? p.id.back() : -1;
    out.resize(m);
    for (std::size_t q = 0; q < m; ++q) {
        FramePair& e = out[q];
        e = {ids[2 * q],        ids[2 * q + 1],    normal[2 * q],
             normal[2 * q + 1], tangential[2 * q], tangential[2 * q + 1]};
        if (!(e.id_i < e.id_j) || e.id_i < id_lo || e.id_j > id_hi)
            throw damaged("hold the pair (" + std::to_string(e.id_i) + ", " +
                          std::to_string(e.id_j) + ")");
        if (!std::isfinite(e.normal_conservative) || !std::isfinite(e.normal_dissipative) ||
            !std::isfinite(e.tangential_x) || !std::isfinite(e.tangential_y))
            throw damaged("hold a non-finite force");
    }
}

std::map<std::string, ParameterValue> RunFileReader::parameters() const {
    h5::Handle pg = h5::openGroup(file_.id(), "parameters");
    std::map<std::string, ParameterValue> out;
    for (const std::string& name : h5::attributeNames(pg.id())) {
        switch (h5::attributeClass(pg.id(), name)) {
        case H5T_STRING:
            out[name] = h5::readStringAttribute(pg.id(), name);
            break;
        case H5T_INTEGER:
            out[name] = h5::readIntAttribute(pg.id(), name);
            break;
        default:
            out[name] = h5::readDoubleAttribute(pg.id(), name);
            break;
        }
    }
    return out;
}

std::vector<double> RunFileReader::observable(const std::string& name) const {
    return h5::readDoubles(file_.id(), "observables/" + name + "/value");
}
std::vector<std::int64_t> RunFileReader::observableSteps(const std::string& name) const {
    return h5::readInts(file_.id(), "observables/" + name + "/step");
}

} // namespace dem

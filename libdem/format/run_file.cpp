#include "libdem/format/run_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <unistd.h>

namespace dem {
namespace {

const char* const kFrameStep = "/particles/all/position/step";
const char* const kFrameTime = "/particles/all/position/time";
constexpr int kStateColumns = 8; // x y vx vy omega fx fy torque
constexpr int kBoxColumns = 8;   // lx ly xlo ylo shear_rate dt reference_offset reference_strain
constexpr std::size_t kTextWidth = 4096; // bytes per parameters text or event detail (NUL included)

/// Time-dependent frame elements: name under /particles/all and trailing shape (N = 0 marker).
struct FrameElement {
    const char* name;
    int width; ///< values per particle; 0 for a box element of fixed shape
};
const FrameElement kParticleElements[] = {{"position", 3}, {"velocity", 3}, {"force", 3},
                                          {"omega", 1},    {"torque", 1},   {"pressure", 1}};
const char* const kBoxElements[] = {"box/edges", "box/lees_edwards/offset",
                                    "box/lees_edwards/shear_velocity"};
const char* const kCheckpointDoubles[] = {"time", "strain"};
const char* const kEventStrings[] = {"wall_clock", "kind", "detail"};

void writeParameter(hid_t group, const NamedParameter& p) {
    std::visit([&](const auto& v) { h5::writeAttribute(group, p.name, v); }, p.value);
}

void syncPath(const std::string& path, bool directory) {
    const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
    if (fd < 0) throw h5::H5Error(path + ": cannot open for sync");
    const int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0 && !directory) throw h5::H5Error(path + ": fsync failed (disk full?)");
}

std::string parentDirectory(const std::string& path) {
    const std::filesystem::path p = std::filesystem::absolute(path).parent_path();
    return p.empty() ? std::string(".") : p.string();
}

/// What every stored particle set must satisfy; a violation means a damaged file.
void validateParticles(const Particles& p, const std::string& path, const std::string& where) {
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
    // Two disks at one point cannot be a state of the model; it is what a zeroed block (whose
    // Fletcher-32 checksum is zero too, so HDF5 accepts it) reads back as.
    std::vector<std::size_t> by_position(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        by_position[i] = i;
    auto key = [&](std::size_t i) { return std::pair{p.x[i], p.y[i]}; };
    std::sort(by_position.begin(), by_position.end(),
              [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    for (std::size_t k = 1; k < by_position.size(); ++k) {
        const std::size_t a = by_position[k - 1], b = by_position[k];
        if (key(a) == key(b))
            throw h5::H5Error(path + ": " + where + ": particles id " + std::to_string(p.id[a]) +
                              " and " + std::to_string(p.id[b]) +
                              " are at the same position (damaged file?)");
    }
}

/// The time-independent particle data (id, species, diameter, mass), sized for a frame or
/// checkpoint.
Particles readStaticParticles(hid_t f, const std::string& path) {
    const std::string g = kParticleGroup;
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

/// Schema 1.1: the neighbour list of each checkpoint.
void createNeighborListSeries(hid_t checkpoints, std::size_t n) {
    h5::Series::create(checkpoints, "list_build_step", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(checkpoints, "list_build_box", H5T_NATIVE_DOUBLE, {2}, 64);
    h5::Series::create(checkpoints, "list_positions", H5T_NATIVE_DOUBLE, {n, 4}, 1);
    // 1.2: the skin criterion's sheared-frame references.
    h5::Series::create(checkpoints, "list_sheared_reference_x", H5T_NATIVE_DOUBLE, {n}, 1);
    // 1.3: the list's skin, which large systems adapt (SkinPolicy).
    h5::Series::create(checkpoints, "list_skin", H5T_NATIVE_DOUBLE, {}, 64);
}

} // namespace

std::string jsonEscape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\t':
            out += "\\t";
            break;
        case '\r':
            out += "\\r";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out;
}

std::string utcNow() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

RunFileWriter::RunFileWriter(std::string path, h5::Handle file)
    : path_(std::move(path)), file_(std::move(file)) {}

RunFileWriter::RunFileWriter(RunFileWriter&& o) noexcept
    : path_(std::move(o.path_)), file_(std::move(o.file_)), n_(o.n_),
      frame_series_(std::move(o.frame_series_)),
      observable_series_(std::move(o.observable_series_)),
      checkpoint_series_(std::move(o.checkpoint_series_)),
      event_series_(std::move(o.event_series_)) {}

RunFileWriter::~RunFileWriter() {
    if (path_.empty()) return; // moved from
    closeSeries();
    file_.close();
    // Uncommitted work is dropped; after a final commit there is no working copy left.
    std::error_code ec;
    std::filesystem::remove(workPath(), ec);
}

RunFileWriter::RunFileWriter(const std::string& path, const RunParameters& params,
                             const RunFileMetadata& meta, const Simulation& sim)
    : path_(path) {
    if (std::filesystem::exists(path)) throw h5::H5Error(path + ": exists; refusing to overwrite");
    std::error_code ec;
    std::filesystem::remove(workPath(), ec); // a stale private copy of a crashed writer
    file_ = h5::createFile(workPath());
    n_ = sim.particles().size();
    const hid_t f = file_.id();
    {
        h5::Handle h5md = h5::createGroup(f, "h5md");
        h5::writeAttribute(h5md.id(), "version", std::vector<int>{1, 1});
        h5::Handle author = h5::createGroup(h5md.id(), "author");
        h5::writeAttribute(author.id(), "name",
                           meta.author.empty() ? std::string("unknown") : meta.author);
        h5::Handle creator = h5::createGroup(h5md.id(), "creator");
        h5::writeAttribute(creator.id(), "name", std::string("dem2d"));
        h5::writeAttribute(creator.id(), "version", meta.creator_version);
        h5::Handle dem2d = h5::createGroup(h5md.id(), "modules/dem2d");
        h5::writeAttribute(dem2d.id(), "version", std::vector<int>{kSchemaMajor, kSchemaMinor});
        h5::writeAttribute(dem2d.id(), "build_type", meta.build_type);
        h5::Handle le = h5::createGroup(h5md.id(), "modules/lees_edwards");
        h5::writeAttribute(le.id(), "version", std::vector<int>{1, 0});
    }
    {
        h5::Handle pg = h5::createGroup(f, "parameters");
        for (const NamedParameter& p : physicsParameters(params))
            writeParameter(pg.id(), p);
        h5::writeAttribute(pg.id(), "threads", static_cast<std::int64_t>(params.threads));
        h5::writeAttribute(pg.id(), "target-steps", params.targetSteps());
        h5::writeAttribute(pg.id(), "kernel", sim.forceField().kernelName());
        h5::writeStringDataset(pg.id(), "scene", meta.scene_text);
    }
    const Particles& p = sim.particles();
    h5::Handle all = h5::createGroup(f, kParticleGroup);
    h5::writeDataset(all.id(), "id", p.id);
    h5::writeDataset(all.id(), "species", p.type);
    std::vector<double> diameter(n_);
    for (std::size_t i = 0; i < n_; ++i)
        diameter[i] = 2.0 * p.radius[i];
    h5::writeDataset(all.id(), "diameter", diameter, {n_});
    h5::writeDataset(all.id(), "mass", p.mass, {n_});
    const hsize_t n = n_;
    auto createValue = [&](const std::string& group, const std::vector<hsize_t>& tail,
                           hsize_t chunk, bool own_clock) {
        h5::Handle g = h5::createGroup(f, group);
        if (own_clock) {
            h5::Series::create(g.id(), "step", H5T_NATIVE_INT64, {}, 1024);
            h5::Series::create(g.id(), "time", H5T_NATIVE_DOUBLE, {}, 1024);
        } else {
            // H5MD: elements sampled with the positions share their step and time by hard link.
            if (H5Lcreate_hard(f, kFrameStep, g.id(), "step", H5P_DEFAULT, H5P_DEFAULT) < 0 ||
                H5Lcreate_hard(f, kFrameTime, g.id(), "time", H5P_DEFAULT, H5P_DEFAULT) < 0)
                throw h5::H5Error(workPath() + ": cannot link step/time of " + group);
        }
        h5::Series::create(g.id(), "value", H5T_NATIVE_DOUBLE, tail, chunk);
    };
    for (const FrameElement& e : kParticleElements) {
        std::vector<hsize_t> tail{n};
        if (e.width > 1) tail.push_back(static_cast<hsize_t>(e.width));
        createValue(std::string(kParticleGroup) + "/" + e.name, tail, 1,
                    std::string(e.name) == "position");
    }
    {
        h5::Handle box = h5::createGroup(all.id(), "box");
        h5::writeAttribute(box.id(), "dimension", static_cast<std::int64_t>(3));
        h5::writeAttribute(box.id(), "boundary",
                           std::vector<std::string>{"periodic", "periodic", "none"});
        h5::writeAttribute(box.id(), "origin_x", sim.box().xlo());
        h5::writeAttribute(box.id(), "origin_y", sim.box().ylo());
        h5::Handle le = h5::createGroup(box.id(), "lees_edwards");
        h5::writeAttribute(le.id(), "shear_direction", static_cast<std::int64_t>(0));
        h5::writeAttribute(le.id(), "shear_plane_normal", static_cast<std::int64_t>(1));
    }
    createValue(std::string(kParticleGroup) + "/box/edges", {3, 3}, 64, false);
    createValue(std::string(kParticleGroup) + "/box/lees_edwards/offset", {}, 64, false);
    createValue(std::string(kParticleGroup) + "/box/lees_edwards/shear_velocity", {}, 64, false);
    for (const std::string& name : observableNames())
        createValue("/observables/" + name, {}, 1024, true);

    h5::Handle cp = h5::createGroup(f, "checkpoints");
    h5::writeAttribute(
        cp.id(), "integrator_phase",
        std::string(
            "after the second half-kick: x, v, omega at t_n; f, tau of x_n with v_(n-1/2)"));
    h5::writeAttribute(
        cp.id(), "random_state",
        std::string(
            "none: the shear run draws no random numbers (placement used /parameters@seed)"));
    h5::Series::create(cp.id(), "step", H5T_NATIVE_INT64, {}, 64);
    for (const char* name : kCheckpointDoubles)
        h5::Series::create(cp.id(), name, H5T_NATIVE_DOUBLE, {}, 64);
    h5::Series::create(cp.id(), "box", H5T_NATIVE_DOUBLE, {kBoxColumns}, 64);
    h5::Series::create(cp.id(), "box_reference_step", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp.id(), "state", H5T_NATIVE_DOUBLE, {n, kStateColumns}, 1);
    h5::Series::create(cp.id(), "contact_first", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp.id(), "contact_count", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp.id(), "contact_ids", H5T_NATIVE_INT64, {2}, 4096);
    h5::Series::create(cp.id(), "contact_springs", H5T_NATIVE_DOUBLE, {2}, 4096);
    h5::Series::create(cp.id(), "frames", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp.id(), "samples", H5T_NATIVE_INT64, {}, 64);
    h5::Series::createStrings(cp.id(), "parameters", kTextWidth);
    createNeighborListSeries(cp.id(), n);

    h5::Handle ev = h5::createGroup(f, "events");
    h5::Series::create(ev.id(), "step", H5T_NATIVE_INT64, {}, 256);
    h5::Series::create(ev.id(), "time", H5T_NATIVE_DOUBLE, {}, 256);
    h5::Series::createStrings(ev.id(), "wall_clock", 32);
    h5::Series::createStrings(ev.id(), "kind", 32);
    h5::Series::createStrings(ev.id(), "detail", kTextWidth);
    openSeries();
}

void RunFileWriter::openSeries() {
    const hid_t f = file_.id();
    frame_series_.clear();
    observable_series_.clear();
    checkpoint_series_.clear();
    event_series_.clear();
    n_ = static_cast<std::size_t>(
        h5::dimensions(h5::openDataset(f, std::string(kParticleGroup) + "/id").id()).at(0));
    auto open = [&](const std::string& group, bool own_clock) {
        TimeSeries t;
        if (own_clock) {
            t.step = h5::Series::open(f, group + "/step", H5T_NATIVE_INT64);
            t.time = h5::Series::open(f, group + "/time", H5T_NATIVE_DOUBLE);
        }
        t.value = h5::Series::open(f, group + "/value", H5T_NATIVE_DOUBLE);
        return t;
    };
    for (const FrameElement& e : kParticleElements)
        frame_series_[e.name] =
            open(std::string(kParticleGroup) + "/" + e.name, std::string(e.name) == "position");
    for (const char* name : kBoxElements)
        frame_series_[name] = open(std::string(kParticleGroup) + "/" + name, false);
    for (const std::string& name : observableNames())
        observable_series_.push_back(open("/observables/" + name, true));
    const std::string cp = "/checkpoints/";
    checkpoint_series_["step"] = h5::Series::open(f, cp + "step", H5T_NATIVE_INT64);
    for (const char* name : kCheckpointDoubles)
        checkpoint_series_[name] = h5::Series::open(f, cp + name, H5T_NATIVE_DOUBLE);
    for (const char* name : {"box", "state", "contact_springs"})
        checkpoint_series_[name] = h5::Series::open(f, cp + name, H5T_NATIVE_DOUBLE);
    for (const char* name : {"box_reference_step", "contact_first", "contact_count", "contact_ids",
                             "frames", "samples"})
        checkpoint_series_[name] = h5::Series::open(f, cp + name, H5T_NATIVE_INT64);
    checkpoint_series_["parameters"] = h5::Series::openStrings(f, cp + "parameters");
    // 1.1: the neighbour list of each checkpoint. A 1.0 file continued by a restart keeps its
    // version and layout (its checkpoints hold no list; restarts from them build afresh).
    if (h5::exists(f, cp + "list_build_step")) {
        checkpoint_series_["list_build_step"] =
            h5::Series::open(f, cp + "list_build_step", H5T_NATIVE_INT64);
        for (const char* name : {"list_build_box", "list_positions"})
            checkpoint_series_[name] = h5::Series::open(f, cp + name, H5T_NATIVE_DOUBLE);
    }
    // 1.2: likewise, a 1.1 file keeps its layout (restarts from its checkpoints build afresh).
    if (h5::exists(f, cp + "list_sheared_reference_x"))
        checkpoint_series_["list_sheared_reference_x"] =
            h5::Series::open(f, cp + "list_sheared_reference_x", H5T_NATIVE_DOUBLE);
    // 1.3: likewise (restarts from a 1.2 file's checkpoints take /parameters@skin).
    if (h5::exists(f, cp + "list_skin"))
        checkpoint_series_["list_skin"] = h5::Series::open(f, cp + "list_skin", H5T_NATIVE_DOUBLE);
    event_series_["step"] = h5::Series::open(f, "/events/step", H5T_NATIVE_INT64);
    event_series_["time"] = h5::Series::open(f, "/events/time", H5T_NATIVE_DOUBLE);
    for (const char* name : kEventStrings)
        event_series_[name] = h5::Series::openStrings(f, std::string("/events/") + name);
}

RunFileWriter RunFileWriter::append(const std::string& path) {
    {
        RunFileReader check(path); // validates the schema before anything is copied
    }
    const std::string work = path + ".partial";
    std::error_code ec;
    std::filesystem::remove(work, ec);
    try {
        std::filesystem::copy_file(path, work);
    } catch (const std::exception& e) {
        std::filesystem::remove(work, ec);
        throw h5::H5Error(work + ": cannot make the working copy (" + e.what() + ")");
    }
    RunFileWriter w(path, h5::openFile(work, true));
    w.openSeries();
    return w;
}

void RunFileWriter::recordPreparation(std::int64_t relaxation_steps, double ke) {
    h5::Handle pg = h5::openGroup(file_.id(), "parameters");
    h5::writeAttribute(pg.id(), "prepared-relaxation-steps", relaxation_steps);
    h5::writeAttribute(pg.id(), "prepared-kinetic-energy", ke);
}

void RunFileWriter::appendFrame(const Simulation& sim, const std::vector<double>& pressure) {
    const Particles& p = sim.particles();
    const LeesEdwardsBox& box = sim.box();
    const std::int64_t step = box.step();
    const double time = static_cast<double>(step) * box.dt();
    TimeSeries& position = frame_series_.at("position");
    position.step.append(&step);
    position.time.append(&time);
    std::vector<double> xyz(3 * n_);
    auto pack = [&](const std::vector<double>& a, const std::vector<double>& b) {
        for (std::size_t i = 0; i < n_; ++i) {
            xyz[3 * i] = a[i];
            xyz[3 * i + 1] = b[i];
            xyz[3 * i + 2] = 0.0;
        }
        return xyz.data();
    };
    auto add = [&](const char* name, const void* row) { frame_series_.at(name).value.append(row); };
    add("position", pack(p.x, p.y));
    add("velocity", pack(p.vx, p.vy));
    add("force", pack(p.fx, p.fy));
    add("omega", p.omega.data());
    add("torque", p.torque.data());
    add("pressure", pressure.data());
    // H5MD triclinic edges: rows are the box vectors a = (Lx,0,0), b = (offset,Ly,0), c = (0,0,1).
    const double edges[9] = {box.lx(), 0.0, 0.0, box.offset(), box.ly(), 0.0, 0.0, 0.0, 1.0};
    add("box/edges", edges);
    const double offset = box.offset(), shear_velocity = box.shearVelocity();
    add("box/lees_edwards/offset", &offset);
    add("box/lees_edwards/shear_velocity", &shear_velocity);
    appendEvent(step, time, "snapshot",
                "{\"frame\": " + std::to_string(position.value.rows() - 1) + "}");
}

void RunFileWriter::appendObservables(std::int64_t step, double time, const Observables& o) {
    const std::vector<double> values = flatten(o);
    for (std::size_t k = 0; k < values.size(); ++k) {
        observable_series_[k].step.append(&step);
        observable_series_[k].time.append(&time);
        observable_series_[k].value.append(&values[k]);
    }
}

void RunFileWriter::appendEvent(std::int64_t step, double time, const std::string& kind,
                                const std::string& detail_json) {
    event_series_.at("step").append(&step);
    event_series_.at("time").append(&time);
    event_series_.at("wall_clock").appendString(utcNow());
    event_series_.at("kind").appendString(kind);
    event_series_.at("detail").appendString(detail_json);
}

void RunFileWriter::appendNeighborList(const NeighborList::BuildRecord& list) {
    auto& cs = checkpoint_series_;
    cs.at("list_build_step").append(&list.step);
    const double list_box[2] = {list.offset, list.strain};
    cs.at("list_build_box").append(list_box);
    std::vector<double> positions(n_ * 4);
    for (std::size_t i = 0; i < n_; ++i) {
        positions[4 * i] = list.x[i];
        positions[4 * i + 1] = list.y[i];
        positions[4 * i + 2] = list.ref_x[i];
        positions[4 * i + 3] = list.ref_y[i];
    }
    cs.at("list_positions").append(positions.data());
    if (cs.count("list_sheared_reference_x")) {
        if (list.sheared_ref_x.size() != n_)
            throw h5::H5Error(path_ + ": neighbour-list record without sheared-frame references");
        cs.at("list_sheared_reference_x").append(list.sheared_ref_x.data());
    }
    if (cs.count("list_skin")) cs.at("list_skin").append(&list.skin);
}

std::int64_t RunFileWriter::appendCheckpoint(const Simulation& sim, const RunParameters& params) {
    const Particles& p = sim.particles();
    const LeesEdwardsBox& box = sim.box();
    const std::int64_t step = box.step();
    const double time = static_cast<double>(step) * box.dt();
    const double strain = box.strain();
    auto& cs = checkpoint_series_;
    const std::int64_t index = static_cast<std::int64_t>(cs.at("step").rows());
    cs.at("step").append(&step);
    cs.at("time").append(&time);
    cs.at("strain").append(&strain);
    const double box_row[kBoxColumns] = {box.lx(),
                                         box.ly(),
                                         box.xlo(),
                                         box.ylo(),
                                         box.shearRate(),
                                         box.dt(),
                                         box.referenceOffset(),
                                         box.referenceStrain()};
    cs.at("box").append(box_row);
    const std::int64_t ref_step = box.referenceStep();
    cs.at("box_reference_step").append(&ref_step);
    std::vector<double> state(n_ * kStateColumns);
    for (std::size_t i = 0; i < n_; ++i) {
        double* row = &state[i * kStateColumns];
        row[0] = p.x[i];
        row[1] = p.y[i];
        row[2] = p.vx[i];
        row[3] = p.vy[i];
        row[4] = p.omega[i];
        row[5] = p.fx[i];
        row[6] = p.fy[i];
        row[7] = p.torque[i];
    }
    cs.at("state").append(state.data());
    const std::vector<ContactRecord> contacts = sim.exportHistory();
    const std::int64_t first = static_cast<std::int64_t>(cs.at("contact_ids").rows());
    const std::int64_t count = static_cast<std::int64_t>(contacts.size());
    std::vector<std::int64_t> ids(2 * contacts.size());
    std::vector<double> springs(2 * contacts.size());
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        ids[2 * k] = contacts[k].id_i;
        ids[2 * k + 1] = contacts[k].id_j;
        springs[2 * k] = contacts[k].sx;
        springs[2 * k + 1] = contacts[k].sy;
    }
    cs.at("contact_ids").appendRows(ids.data(), contacts.size());
    cs.at("contact_springs").appendRows(springs.data(), contacts.size());
    cs.at("contact_first").append(&first);
    cs.at("contact_count").append(&count);
    const std::int64_t frames = static_cast<std::int64_t>(frame_series_.at("position").step.rows());
    const std::int64_t samples = static_cast<std::int64_t>(observable_series_.front().step.rows());
    cs.at("frames").append(&frames);
    cs.at("samples").append(&samples);
    cs.at("parameters").appendString(parametersToText(params));
    if (cs.count("list_build_step")) appendNeighborList(sim.neighborListRecord());

    appendEvent(step, time, "checkpoint",
                "{\"checkpoint\": " + std::to_string(index) +
                    ", \"contacts\": " + std::to_string(count) + "}");
    return index;
}

void RunFileWriter::closeSeries() {
    frame_series_.clear();
    observable_series_.clear();
    checkpoint_series_.clear();
    event_series_.clear();
}

void RunFileWriter::discardAndRecord(std::int64_t step, double time, const std::string& kind,
                                     const std::string& detail_json) {
    closeSeries();
    file_.close();
    std::error_code ec;
    std::filesystem::remove(workPath(), ec);
    if (!std::filesystem::exists(path_)) return; // nothing was ever committed
    std::filesystem::copy_file(path_, workPath());
    file_ = h5::openFile(workPath(), true);
    openSeries();
    appendEvent(step, time, kind, detail_json);
    commit(false);
}

void RunFileWriter::commit(bool keep_writing) {
    if (H5Fflush(file_.id(), H5F_SCOPE_GLOBAL) < 0)
        throw h5::H5Error(workPath() + ": flush failed (disk full?)");
    closeSeries();
    file_.close();
    syncPath(workPath(), false);
    std::error_code ec;
    std::filesystem::rename(workPath(), path_, ec);
    if (ec)
        throw h5::H5Error(path_ + ": cannot replace with the new checkpoint (" + ec.message() +
                          ")");
    syncPath(parentDirectory(path_), true);
    if (!keep_writing) return;
    // Keep writing on a fresh private copy: the committed file is never touched again.
    try {
        std::filesystem::copy_file(path_, workPath());
    } catch (const std::exception& e) {
        std::filesystem::remove(workPath(), ec);
        throw h5::H5Error(workPath() + ": cannot make the working copy (" + std::string(e.what()) +
                          ")");
    }
    file_ = h5::openFile(workPath(), true);
    openSeries();
}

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
    frame_steps_ = h5::readInts(f, kFrameStep);
    checkpoint_steps_ = h5::readInts(f, "/checkpoints/step");
}

Checkpoint RunFileReader::checkpoint(std::size_t k) const {
    if (k >= checkpoint_steps_.size())
        throw std::out_of_range(path_ + ": checkpoint " + std::to_string(k) +
                                " does not exist (file has " +
                                std::to_string(checkpoint_steps_.size()) + ")");
    const hid_t f = file_.id();
    const std::string g = kParticleGroup, cp = "/checkpoints/";
    Checkpoint c;
    c.step = checkpoint_steps_[k];
    c.time = h5::readDoubleRows(f, cp + "time", k, 1).at(0);
    c.strain = h5::readDoubleRows(f, cp + "strain", k, 1).at(0);
    c.particles = readStaticParticles(f, path_);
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
    validateParticles(p, path_, "checkpoint " + std::to_string(k));
    const std::vector<double> b = h5::readDoubleRows(f, cp + "box", k, 1);
    if (b.size() != kBoxColumns) throw h5::H5Error(path_ + ": checkpoint box must have 8 columns");
    for (double v : b)
        if (!std::isfinite(v))
            throw h5::H5Error(path_ + ": checkpoint " + std::to_string(k) +
                              " has a non-finite box (damaged file?)");
    if (!(b[0] > 0.0 && b[1] > 0.0 && b[5] > 0.0))
        throw h5::H5Error(path_ + ": checkpoint " + std::to_string(k) +
                          " has a non-positive box or time step (damaged file?)");
    c.box = LeesEdwardsBox(b[0], b[1], b[4], b[5]);
    c.box.setOrigin(b[2], b[3]);
    c.box.setReference(h5::readIntRows(f, cp + "box_reference_step", k, 1).at(0), b[6], b[7]);
    c.box.setStep(c.step);
    const std::int64_t first = h5::readIntRows(f, cp + "contact_first", k, 1).at(0);
    const std::int64_t count = h5::readIntRows(f, cp + "contact_count", k, 1).at(0);
    if (first < 0 || count < 0)
        throw h5::H5Error(path_ + ": checkpoint " + std::to_string(k) +
                          " has a negative contact range");
    const std::vector<std::int64_t> pair_ids = h5::readIntRows(f, cp + "contact_ids", first, count);
    const std::vector<double> springs = h5::readDoubleRows(f, cp + "contact_springs", first, count);
    c.contacts.resize(static_cast<std::size_t>(count));
    for (std::size_t q = 0; q < c.contacts.size(); ++q)
        c.contacts[q] = {pair_ids[2 * q], pair_ids[2 * q + 1], springs[2 * q], springs[2 * q + 1]};
    const std::vector<std::string> params = h5::readStrings(f, cp + "parameters");
    if (k >= params.size())
        throw h5::H5Error(path_ + ": checkpoint " + std::to_string(k) + " has no parameters");
    try {
        c.parameters = parametersFromText(params[k]);
    } catch (const std::exception& e) {
        throw h5::H5Error(path_ + ": checkpoint " + std::to_string(k) + " parameters: " + e.what());
    }
    if (h5::exists(f, cp + "list_build_step")) {
        const std::int64_t build_step = h5::readIntRows(f, cp + "list_build_step", k, 1).at(0);
        {
            const std::string where = path_ + ": checkpoint " + std::to_string(k);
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
            NeighborList::BuildRecord r;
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
    if (k >= frame_steps_.size())
        throw std::out_of_range(path_ + ": frame " + std::to_string(k) +
                                " does not exist (file has " + std::to_string(frame_steps_.size()) +
                                ")");
    const hid_t f = file_.id();
    const std::string g = kParticleGroup;
    Frame fr;
    fr.step = frame_steps_[k];
    fr.time = h5::readDoubleRows(f, kFrameTime, k, 1).at(0);
    fr.particles = readStaticParticles(f, path_);
    const std::size_t n = fr.particles.size();
    auto row = [&](const std::string& name, std::size_t width) {
        std::vector<double> r = h5::readDoubleRow(f, g + "/" + name + "/value", k);
        if (r.size() != n * width)
            throw h5::H5Error(path_ + ": " + name + " has " + std::to_string(r.size()) +
                              " values in frame " + std::to_string(k) + ", expected " +
                              std::to_string(n * width));
        return r;
    };
    const auto pos = row("position", 3), vel = row("velocity", 3), force = row("force", 3);
    const auto omega = row("omega", 1), torque = row("torque", 1);
    fr.pressure = row("pressure", 1);
    Particles& p = fr.particles;
    for (std::size_t i = 0; i < n; ++i) {
        p.x[i] = pos[3 * i];
        p.y[i] = pos[3 * i + 1];
        p.vx[i] = vel[3 * i];
        p.vy[i] = vel[3 * i + 1];
        p.fx[i] = force[3 * i];
        p.fy[i] = force[3 * i + 1];
        p.omega[i] = omega[i];
        p.torque[i] = torque[i];
    }
    const std::vector<double> edges = h5::readDoubleRow(f, g + "/box/edges/value", k);
    if (edges.size() != 9) throw h5::H5Error(path_ + ": box/edges must be 3x3");
    validateParticles(p, path_, "frame " + std::to_string(k));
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
    return fr;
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

#include "libdem/format/run_file_writer.hpp"

#include "libdem/format/committed_file.hpp"
#include "libdem/format/layout.hpp"
#include "libdem/format/run_file_reader.hpp"
#include "libdem/format/schema.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <stdexcept>

namespace dem {
using namespace layout;
namespace {

void writeParameter(hid_t group, const NamedParameter& p) {
    std::visit([&](const auto& v) { h5::writeAttribute(group, p.name, v); }, p.value);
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

/// The columns of a checkpoint table (/checkpoints, /preparation/checkpoints) for n particles.
void createCheckpointSeries(hid_t cp, std::size_t n_particles) {
    const hsize_t n = n_particles;
    h5::Series::create(cp, "step", H5T_NATIVE_INT64, {}, 64);
    for (const char* name : kCheckpointDoubles)
        h5::Series::create(cp, name, H5T_NATIVE_DOUBLE, {}, 64);
    h5::Series::create(cp, "box", H5T_NATIVE_DOUBLE, {kBoxColumns}, 64);
    h5::Series::create(cp, "box_reference_step", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp, "state", H5T_NATIVE_DOUBLE, {n, kStateColumns}, 1);
    h5::Series::create(cp, "contact_first", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp, "contact_count", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp, "contact_ids", H5T_NATIVE_INT64, {2}, 4096);
    h5::Series::create(cp, "contact_springs", H5T_NATIVE_DOUBLE, {2}, 4096);
    h5::Series::create(cp, "frames", H5T_NATIVE_INT64, {}, 64);
    h5::Series::create(cp, "samples", H5T_NATIVE_INT64, {}, 64);
    h5::Series::createStrings(cp, "parameters", kTextWidth);
    createNeighborListSeries(cp, n);
}

/// The time-independent particle data (id, species, diameter, mass) of `p`, in `group`.
void writeStaticParticles(hid_t group, const Particles& p) {
    h5::writeDataset(group, "id", p.id);
    h5::writeDataset(group, "species", p.type);
    std::vector<double> diameter(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        diameter[i] = 2.0 * p.radius[i];
    h5::writeDataset(group, "diameter", diameter, {p.size()});
    h5::writeDataset(group, "mass", p.mass, {p.size()});
}

/// The columns of the checkpoint table at `cp` ("/checkpoints/"), as far as its version has them.
std::map<std::string, h5::Series> openCheckpointSeries(hid_t f, const std::string& cp) {
    std::map<std::string, h5::Series> series;
    series["step"] = h5::Series::open(f, cp + "step", H5T_NATIVE_INT64);
    for (const char* name : kCheckpointDoubles)
        series[name] = h5::Series::open(f, cp + name, H5T_NATIVE_DOUBLE);
    for (const char* name : {"box", "state", "contact_springs"})
        series[name] = h5::Series::open(f, cp + name, H5T_NATIVE_DOUBLE);
    for (const char* name : {"box_reference_step", "contact_first", "contact_count", "contact_ids",
                             "frames", "samples"})
        series[name] = h5::Series::open(f, cp + name, H5T_NATIVE_INT64);
    series["parameters"] = h5::Series::openStrings(f, cp + "parameters");
    // 1.1: the neighbour list of each checkpoint. A 1.0 file continued by a restart keeps its
    // version and layout (its checkpoints hold no list; restarts from them build afresh).
    if (h5::exists(f, cp + "list_build_step")) {
        series["list_build_step"] = h5::Series::open(f, cp + "list_build_step", H5T_NATIVE_INT64);
        for (const char* name : {"list_build_box", "list_positions"})
            series[name] = h5::Series::open(f, cp + name, H5T_NATIVE_DOUBLE);
    }
    // 1.2: likewise, a 1.1 file keeps its layout (restarts from its checkpoints build afresh).
    if (h5::exists(f, cp + "list_sheared_reference_x"))
        series["list_sheared_reference_x"] =
            h5::Series::open(f, cp + "list_sheared_reference_x", H5T_NATIVE_DOUBLE);
    // 1.3: likewise (restarts from a 1.2 file's checkpoints take /parameters@skin).
    if (h5::exists(f, cp + "list_skin"))
        series["list_skin"] = h5::Series::open(f, cp + "list_skin", H5T_NATIVE_DOUBLE);
    return series;
}

} // namespace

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
      preparation_series_(std::move(o.preparation_series_)),
      pair_series_(std::move(o.pair_series_)), event_series_(std::move(o.event_series_)) {}

RunFileWriter::~RunFileWriter() {
    if (path_.empty()) return; // moved from
    closeSeries();
    file_.close();
    // Uncommitted work is dropped; after a final commit there is no working copy left.
    std::error_code ec;
    std::filesystem::remove(workPath(), ec);
}

RunFileWriter::RunFileWriter(const std::string& path, const RunParameters& params,
                             const RunFileMetadata& meta, const Particles& p,
                             const LeesEdwardsBox& initial_box)
    : path_(path) {
    startFile();
    const hid_t f = file_.id();
    writeHeader(f, params, meta, kRunMinor);
    createRunLayout(f, p, initial_box, true);
    createEvents(f);
    openSeries();
}

RunFileWriter RunFileWriter::forPreparation(const std::string& path, const RunParameters& params,
                                            const RunFileMetadata& meta,
                                            const Particles& placement) {
    RunFileWriter w(path, h5::Handle());
    w.startFile();
    const hid_t f = w.file_.id();
    writeHeader(f, params, meta, kPreparationMinor);
    {
        h5::Handle pg = h5::createGroup(f, kPreparationGroup);
        writeStaticParticles(pg.id(), placement);
        h5::Handle cp = h5::createGroup(pg.id(), "checkpoints");
        createCheckpointSeries(cp.id(), placement.size());
    }
    createEvents(f);
    w.openSeries();
    return w;
}

void RunFileWriter::beginRun(const Particles& p, const LeesEdwardsBox& initial_box) {
    if (h5::exists(file_.id(), kParticleGroup))
        throw h5::H5Error(path_ + ": the run has begun already");
    closeSeries();
    // A preparation file an older version started keeps its minor: frames without pairs.
    createRunLayout(file_.id(), p, initial_box, fileMinor() >= kPairsMinor);
    openSeries();
}

void RunFileWriter::startFile() {
    if (std::filesystem::exists(path_))
        throw h5::H5Error(path_ + ": exists; refusing to overwrite");
    std::error_code ec;
    std::filesystem::remove(workPath(), ec); // a stale private copy of a crashed writer
    file_ = h5::createFile(workPath());
}

void RunFileWriter::writeHeader(hid_t f, const RunParameters& params, const RunFileMetadata& meta,
                                int minor) {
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
        h5::writeAttribute(dem2d.id(), "version", std::vector<int>{kSchemaMajor, minor});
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
        h5::writeAttribute(pg.id(), "kernel", meta.kernel);
        h5::writeStringDataset(pg.id(), "scene", meta.scene_text);
    }
}

void RunFileWriter::createRunLayout(hid_t f, const Particles& p, const LeesEdwardsBox& initial_box,
                                    bool with_pairs) {
    h5::Handle all = h5::createGroup(f, kParticleGroup);
    writeStaticParticles(all.id(), p);
    const hsize_t n = p.size();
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
        h5::writeAttribute(box.id(), "origin_x", initial_box.xlo());
        h5::writeAttribute(box.id(), "origin_y", initial_box.ylo());
        h5::Handle le = h5::createGroup(box.id(), "lees_edwards");
        h5::writeAttribute(le.id(), "shear_direction", static_cast<std::int64_t>(0));
        h5::writeAttribute(le.id(), "shear_plane_normal", static_cast<std::int64_t>(1));
    }
    createValue(std::string(kParticleGroup) + "/box/edges", {3, 3}, 64, false);
    createValue(std::string(kParticleGroup) + "/box/lees_edwards/offset", {}, 64, false);
    createValue(std::string(kParticleGroup) + "/box/lees_edwards/shear_velocity", {}, 64, false);
    for (const std::string& name : observableNames())
        createValue("/observables/" + name, {}, 1024, true);
    if (with_pairs) {
        h5::Handle pairs = h5::createGroup(f, kPairGroup);
        for (const char* name : kPairFrameColumns)
            h5::Series::create(pairs.id(), name, H5T_NATIVE_INT64, {}, 64);
        // 4096 rows (128 KiB of forces) per chunk: a frame of N = 8192 reads a few chunks.
        h5::Series::create(pairs.id(), "ids", H5T_NATIVE_INT64, {2}, 4096);
        h5::Series::create(pairs.id(), "normal", H5T_NATIVE_DOUBLE, {2}, 4096);
        h5::Series::create(pairs.id(), "tangential", H5T_NATIVE_DOUBLE, {2}, 4096);
    }

    h5::Handle cp = h5::createGroup(f, "checkpoints");
    h5::writeAttribute(
        cp.id(), "integrator_phase",
        std::string(
            "after the second half-kick: x, v, omega at t_n; f, tau of x_n with v_(n-1/2)"));
    h5::writeAttribute(
        cp.id(), "random_state",
        std::string(
            "none: the shear run draws no random numbers (placement used /parameters@seed)"));
    createCheckpointSeries(cp.id(), n);
}

void RunFileWriter::createEvents(hid_t f) {
    h5::Handle ev = h5::createGroup(f, "events");
    h5::Series::create(ev.id(), "step", H5T_NATIVE_INT64, {}, 256);
    h5::Series::create(ev.id(), "time", H5T_NATIVE_DOUBLE, {}, 256);
    h5::Series::createStrings(ev.id(), "wall_clock", 32);
    h5::Series::createStrings(ev.id(), "kind", 32);
    h5::Series::createStrings(ev.id(), "detail", kTextWidth);
}

void RunFileWriter::openSeries() {
    const hid_t f = file_.id();
    closeSeries();
    const bool run = h5::exists(f, kParticleGroup);
    const std::string ids =
        std::string(run ? kParticleGroup : kPreparationGroup) + "/id"; // a preparation only
    n_ = static_cast<std::size_t>(h5::dimensions(h5::openDataset(f, ids).id()).at(0));
    auto open = [&](const std::string& group, bool own_clock) {
        TimeSeries t;
        if (own_clock) {
            t.step = h5::Series::open(f, group + "/step", H5T_NATIVE_INT64);
            t.time = h5::Series::open(f, group + "/time", H5T_NATIVE_DOUBLE);
        }
        t.value = h5::Series::open(f, group + "/value", H5T_NATIVE_DOUBLE);
        return t;
    };
    if (run) {
        for (const FrameElement& e : kParticleElements)
            frame_series_[e.name] =
                open(std::string(kParticleGroup) + "/" + e.name, std::string(e.name) == "position");
        for (const char* name : kBoxElements)
            frame_series_[name] = open(std::string(kParticleGroup) + "/" + name, false);
        for (const std::string& name : observableNames())
            observable_series_.push_back(open("/observables/" + name, true));
        checkpoint_series_ = openCheckpointSeries(f, "/checkpoints/");
        if (h5::exists(f, kPairGroup)) {
            const std::string g = std::string(kPairGroup) + "/";
            for (const char* name : {"first", "count", "ids"})
                pair_series_[name] = h5::Series::open(f, g + name, H5T_NATIVE_INT64);
            for (const char* name : {"normal", "tangential"})
                pair_series_[name] = h5::Series::open(f, g + name, H5T_NATIVE_DOUBLE);
        }
    }
    if (h5::exists(f, kPreparationGroup))
        preparation_series_ =
            openCheckpointSeries(f, std::string(kPreparationGroup) + "/checkpoints/");
    event_series_["step"] = h5::Series::open(f, "/events/step", H5T_NATIVE_INT64);
    event_series_["time"] = h5::Series::open(f, "/events/time", H5T_NATIVE_DOUBLE);
    for (const char* name : kEventStrings)
        event_series_[name] = h5::Series::openStrings(f, std::string("/events/") + name);
}

RunFileWriter RunFileWriter::append(const std::string& path) {
    {
        RunFileReader check(path); // validates the schema before anything is copied
    }
    makeWorkingCopy(path);
    RunFileWriter w(path, h5::openFile(workingCopyOf(path), true));
    w.openSeries();
    return w;
}

void RunFileWriter::recordPreparation(std::int64_t relaxation_steps, double ke) {
    h5::Handle pg = h5::openGroup(file_.id(), "parameters");
    h5::writeAttribute(pg.id(), "prepared-relaxation-steps", relaxation_steps);
    h5::writeAttribute(pg.id(), "prepared-kinetic-energy", ke);
}

void RunFileWriter::appendFrame(const Frame& frame) {
    const Particles& p = frame.particles;
    if (p.size() != n_ || frame.pressure.size() != n_)
        throw h5::H5Error(path_ + ": a frame of " + std::to_string(p.size()) +
                          " particles does not fit a file of " + std::to_string(n_));
    const std::int64_t step = frame.step;
    const double time = frame.time;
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
    add("pressure", frame.pressure.data());
    // H5MD triclinic edges: rows are the box vectors a = (Lx,0,0), b = (offset,Ly,0), c = (0,0,1).
    const double edges[9] = {frame.lx, 0.0, 0.0, frame.offset, frame.ly, 0.0, 0.0, 0.0, 1.0};
    add("box/edges", edges);
    const double offset = frame.offset, shear_velocity = frame.shear_velocity;
    add("box/lees_edwards/offset", &offset);
    add("box/lees_edwards/shear_velocity", &shear_velocity);
    if (!pair_series_.empty()) appendPairs(frame);
    appendEvent(step, time, "snapshot",
                Json{{"frame", static_cast<std::int64_t>(position.value.rows()) - 1}});
}

void RunFileWriter::appendPairs(const Frame& frame) {
    if (!frame.pairs)
        throw std::logic_error(path_ + ": a frame without its pairs, in a file that stores them");
    const std::vector<FramePair>& pairs = *frame.pairs;
    const std::size_t m = pairs.size();
    std::vector<std::int64_t> ids(2 * m);
    std::vector<double> normal(2 * m), tangential(2 * m);
    for (std::size_t k = 0; k < m; ++k) {
        ids[2 * k] = pairs[k].id_i;
        ids[2 * k + 1] = pairs[k].id_j;
        normal[2 * k] = pairs[k].normal_conservative;
        normal[2 * k + 1] = pairs[k].normal_dissipative;
        tangential[2 * k] = pairs[k].tangential_x;
        tangential[2 * k + 1] = pairs[k].tangential_y;
    }
    const std::int64_t first = static_cast<std::int64_t>(pair_series_.at("ids").rows());
    const std::int64_t count = static_cast<std::int64_t>(m);
    pair_series_.at("ids").appendRows(ids.data(), m);
    pair_series_.at("normal").appendRows(normal.data(), m);
    pair_series_.at("tangential").appendRows(tangential.data(), m);
    pair_series_.at("first").append(&first);
    pair_series_.at("count").append(&count);
}

int RunFileWriter::fileMinor() const {
    h5::Handle mod = h5::openGroup(file_.id(), "h5md/modules/dem2d");
    return h5::readIntVectorAttribute(mod.id(), "version").at(1);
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
                                const Json& detail) {
    event_series_.at("step").append(&step);
    event_series_.at("time").append(&time);
    event_series_.at("wall_clock").appendString(utcNow());
    event_series_.at("kind").appendString(kind);
    event_series_.at("detail").appendString(jsonText(detail));
}

void RunFileWriter::appendNeighborList(std::map<std::string, h5::Series>& cs,
                                       const NeighborListRecord& list) {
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

std::int64_t RunFileWriter::appendCheckpoint(const Checkpoint& c) {
    if (checkpoint_series_.empty())
        throw h5::H5Error(path_ + ": a checkpoint of the run before the run began (beginRun)");
    const std::int64_t frames = static_cast<std::int64_t>(frame_series_.at("position").step.rows());
    const std::int64_t samples = static_cast<std::int64_t>(observable_series_.front().step.rows());
    const std::int64_t index = appendCheckpointRow(checkpoint_series_, c, frames, samples);
    appendEvent(
        c.step, c.time, "checkpoint",
        Json{{"checkpoint", index}, {"contacts", static_cast<std::int64_t>(c.contacts.size())}});
    return index;
}

std::int64_t RunFileWriter::appendPreparationCheckpoint(const Checkpoint& c) {
    if (preparation_series_.empty())
        throw h5::H5Error(path_ + ": a preparation checkpoint in a file without /preparation");
    const std::int64_t index = appendCheckpointRow(preparation_series_, c, 0, 0);
    appendEvent(0, 0.0, "preparation-checkpoint",
                Json{{"checkpoint", index},
                     {"relaxation_step", c.step},
                     {"contacts", static_cast<std::int64_t>(c.contacts.size())}});
    return index;
}

std::int64_t RunFileWriter::appendCheckpointRow(std::map<std::string, h5::Series>& cs,
                                                const Checkpoint& c, std::int64_t frames,
                                                std::int64_t samples) {
    const Particles& p = c.particles;
    const LeesEdwardsBox& box = c.box;
    if (p.size() != n_)
        throw h5::H5Error(path_ + ": a checkpoint of " + std::to_string(p.size()) +
                          " particles does not fit a file of " + std::to_string(n_));
    const std::int64_t step = c.step;
    const double time = c.time;
    const double strain = c.strain;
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
    const std::vector<ContactRecord>& contacts = c.contacts;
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
    cs.at("frames").append(&frames);
    cs.at("samples").append(&samples);
    cs.at("parameters").appendString(parametersToText(c.parameters));
    if (cs.count("list_build_step")) {
        if (!c.neighbor_list)
            throw h5::H5Error(path_ + ": a checkpoint without its neighbour list (the file has one "
                                      "for every checkpoint)");
        appendNeighborList(cs, *c.neighbor_list);
    }

    return index;
}

void RunFileWriter::closeSeries() {
    frame_series_.clear();
    observable_series_.clear();
    checkpoint_series_.clear();
    preparation_series_.clear();
    pair_series_.clear();
    event_series_.clear();
}

void RunFileWriter::discardAndRecord(std::int64_t step, double time, const std::string& kind,
                                     const Json& detail) {
    closeSeries();
    file_.close();
    std::error_code ec;
    std::filesystem::remove(workPath(), ec);
    if (!std::filesystem::exists(path_)) return; // nothing was ever committed
    std::filesystem::copy_file(path_, workPath());
    file_ = h5::openFile(workPath(), true);
    openSeries();
    appendEvent(step, time, kind, detail);
    commit(false);
}

void RunFileWriter::commit(bool keep_writing) {
    if (H5Fflush(file_.id(), H5F_SCOPE_GLOBAL) < 0)
        throw h5::H5Error(workPath() + ": flush failed (disk full?)");
    closeSeries();
    file_.close();
    replaceWithWorkingCopy(path_);
    if (!keep_writing) return;
    // Keep writing on a fresh private copy: the committed file is never touched again.
    makeWorkingCopy(path_);
    file_ = h5::openFile(workPath(), true);
    openSeries();
}

std::size_t RunFileWriter::eventDetailBytes() {
    return kTextWidth - 1;
}

std::string RunFileWriter::workPath() const {
    return workingCopyOf(path_);
}

} // namespace dem

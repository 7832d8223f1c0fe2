#include "libdem/io/run_file.hpp"

#include <stdexcept>

namespace dem {
namespace {

const char* const kLeesEdwards = "/particles/all/box/lees_edwards";

void writeParameter(hid_t group, const NamedParameter& p) {
    std::visit([&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>)
            h5::writeAttribute(group, p.name, v);
        else
            h5::writeAttribute(group, p.name, v);
    }, p.value);
}

} // namespace

RunFileWriter::TimeSeries RunFileWriter::makeSeries(hid_t group, const std::string& name,
                                                    const std::vector<hsize_t>& tail,
                                                    hsize_t chunk_rows) {
    h5::Handle g = h5::createGroup(group, name);
    TimeSeries s;
    s.step = h5::Series::create(g.id(), "step", H5T_NATIVE_INT64, {}, 1024);
    s.time = h5::Series::create(g.id(), "time", H5T_NATIVE_DOUBLE, {}, 1024);
    s.value = h5::Series::create(g.id(), "value", H5T_NATIVE_DOUBLE, tail, chunk_rows);
    return s;
}

RunFileWriter::RunFileWriter(const std::string& path, const RunParameters& params,
                             const RunFileMetadata& meta, const Simulation& sim)
    : path_(path), n_(sim.particles().size()), file_(h5::createFile(path)) {
    const hid_t f = file_.id();
    {
        h5::Handle h5md = h5::createGroup(f, "h5md");
        h5::writeAttribute(h5md.id(), "version", std::vector<int>{1, 1});
        h5::Handle author = h5::createGroup(h5md.id(), "author");
        h5::writeAttribute(author.id(), "name", std::string("dem2d user"));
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
        for (const NamedParameter& p : physicsParameters(params)) writeParameter(pg.id(), p);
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
    for (std::size_t i = 0; i < n_; ++i) diameter[i] = 2.0 * p.radius[i];
    h5::writeDataset(all.id(), "diameter", diameter, {n_});
    h5::writeDataset(all.id(), "mass", p.mass, {n_});
    {
        h5::Handle box = h5::createGroup(all.id(), "box");
        h5::writeAttribute(box.id(), "dimension", static_cast<std::int64_t>(3));
        h5::writeAttribute(box.id(), "boundary", std::vector<std::string>{"periodic", "periodic", "none"});
        h5::writeAttribute(box.id(), "origin_x", sim.box().xlo());
        h5::writeAttribute(box.id(), "origin_y", sim.box().ylo());
        frame_series_["box/edges"] = makeSeries(box.id(), "edges", {3, 3}, 64);
        h5::Handle le = h5::createGroup(box.id(), "lees_edwards");
        h5::writeAttribute(le.id(), "shear_direction", static_cast<std::int64_t>(0));
        h5::writeAttribute(le.id(), "shear_plane_normal", static_cast<std::int64_t>(1));
        frame_series_["box/lees_edwards/offset"] = makeSeries(le.id(), "offset", {}, 64);
        frame_series_["box/lees_edwards/shear_velocity"] = makeSeries(le.id(), "shear_velocity", {}, 64);
    }
    const hsize_t n = n_;
    for (const char* name : {"position", "velocity", "force"}) frame_series_[name] = makeSeries(all.id(), name, {n, 3}, 1);
    for (const char* name : {"omega", "torque", "pressure"}) frame_series_[name] = makeSeries(all.id(), name, {n}, 1);

    h5::Handle obs = h5::createGroup(f, "observables");
    for (const std::string& name : observableNames()) observable_series_.push_back(makeSeries(obs.id(), name, {}, 1024));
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
    auto add = [&](const char* name, const void* row) { frame_series_.at(name).append(step, time, row); };
    std::vector<double> xyz(3 * n_);
    auto pack = [&](const std::vector<double>& a, const std::vector<double>& b) {
        for (std::size_t i = 0; i < n_; ++i) {
            xyz[3 * i] = a[i];
            xyz[3 * i + 1] = b[i];
            xyz[3 * i + 2] = 0.0;
        }
        return xyz.data();
    };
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
}

void RunFileWriter::appendObservables(std::int64_t step, double time, const Observables& o) {
    const std::vector<double> values = flatten(o);
    for (std::size_t k = 0; k < values.size(); ++k) observable_series_[k].append(step, time, &values[k]);
}

void RunFileWriter::flush() {
    if (H5Fflush(file_.id(), H5F_SCOPE_GLOBAL) < 0) throw h5::H5Error(path_ + ": flush failed (disk full?)");
}

RunFileReader::RunFileReader(const std::string& path) : path_(path), file_(h5::openFile(path, false)) {
    const hid_t f = file_.id();
    if (!h5::exists(f, "h5md")) throw h5::H5Error(path + ": not an H5MD file (no /h5md group)");
    if (!h5::exists(f, "h5md/modules/dem2d"))
        throw h5::H5Error(path + ": H5MD file not written by dem2d (no /h5md/modules/dem2d)");
    h5::Handle mod = h5::openGroup(f, "h5md/modules/dem2d");
    std::vector<int> v = h5::readIntVectorAttribute(mod.id(), "version");
    if (v.size() != 2) throw h5::H5Error(path + ": schema version must be [major, minor]");
    version_ = {v[0], v[1]};
    if (version_.major != kSchemaMajor)
        throw h5::H5Error(path + ": schema version " + std::to_string(v[0]) + "." + std::to_string(v[1]) +
                          " is not readable by this dem2d (schema " + std::to_string(kSchemaMajor) + "." +
                          std::to_string(kSchemaMinor) + "): major versions differ");
    frame_steps_ = h5::readInts(f, std::string(kParticleGroup) + "/position/step");
}

Frame RunFileReader::frame(std::size_t k) const {
    if (k >= frame_steps_.size())
        throw std::out_of_range(path_ + ": frame " + std::to_string(k) + " does not exist (file has " +
                                std::to_string(frame_steps_.size()) + ")");
    const hid_t f = file_.id();
    const std::string g = kParticleGroup;
    Frame fr;
    fr.step = frame_steps_[k];
    fr.time = h5::readDoubles(f, g + "/position/time").at(k);
    const std::vector<std::int64_t> ids = h5::readInts(f, g + "/id");
    const std::vector<std::int64_t> species = h5::readInts(f, g + "/species");
    const std::vector<double> diameter = h5::readDoubles(f, g + "/diameter");
    const std::vector<double> mass = h5::readDoubles(f, g + "/mass");
    const std::size_t n = ids.size();
    if (species.size() != n || diameter.size() != n || mass.size() != n)
        throw h5::H5Error(path_ + ": id, species, diameter and mass have different lengths");
    auto row = [&](const std::string& name, std::size_t width) {
        std::vector<double> r = h5::readDoubleRow(f, g + "/" + name + "/value", k);
        if (r.size() != n * width)
            throw h5::H5Error(path_ + ": " + name + " has " + std::to_string(r.size()) + " values in frame " +
                              std::to_string(k) + ", expected " + std::to_string(n * width));
        return r;
    };
    const auto pos = row("position", 3), vel = row("velocity", 3), force = row("force", 3);
    const auto omega = row("omega", 1), torque = row("torque", 1);
    fr.pressure = row("pressure", 1);
    Particles& p = fr.particles;
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        p.id[i] = ids[i];
        p.type[i] = static_cast<int>(species[i]);
        p.radius[i] = 0.5 * diameter[i];
        p.mass[i] = mass[i];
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
        case H5T_STRING: out[name] = h5::readStringAttribute(pg.id(), name); break;
        case H5T_INTEGER: out[name] = h5::readIntAttribute(pg.id(), name); break;
        default: out[name] = h5::readDoubleAttribute(pg.id(), name); break;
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

#include "libdem/format/h5.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>

namespace dem::h5 {
namespace {

[[noreturn]] void fail(hid_t loc, const std::string& what) {
    std::string file = loc >= 0 ? fileName(loc) : std::string();
    throw H5Error((file.empty() ? std::string() : file + ": ") + what);
}

/// The object's path in its file ("/events/detail").
std::string objectName(hid_t obj) {
    const ssize_t len = H5Iget_name(obj, nullptr, 0);
    if (len <= 0) return "?";
    std::string s(static_cast<std::size_t>(len) + 1, '\0');
    H5Iget_name(obj, s.data(), s.size());
    s.resize(static_cast<std::size_t>(len));
    return s;
}

hid_t check(hid_t id, hid_t loc, const std::string& what) {
    if (id < 0) fail(loc, what);
    return id;
}

void checkStatus(herr_t status, hid_t loc, const std::string& what) {
    if (status < 0) fail(loc, what);
}

/// A chunk whose index entry is lost reads as the fill value without an error: make that value
/// one no writer produces (NaN, INT64_MIN), so readers that validate what they read catch it.
void setCorruptionFill(hid_t dcpl, hid_t type) {
    if (H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        H5Pset_fill_value(dcpl, H5T_NATIVE_DOUBLE, &nan);
    } else if (H5Tequal(type, H5T_NATIVE_INT64) > 0) {
        const std::int64_t lowest = std::numeric_limits<std::int64_t>::min();
        H5Pset_fill_value(dcpl, H5T_NATIVE_INT64, &lowest);
    } else if (H5Tequal(type, H5T_NATIVE_INT32) > 0) {
        const std::int32_t lowest = std::numeric_limits<std::int32_t>::min();
        H5Pset_fill_value(dcpl, H5T_NATIVE_INT32, &lowest);
    }
}

Handle stringType(std::size_t length) {
    Handle t(H5Tcopy(H5T_C_S1));
    H5Tset_size(t.id(), length == 0 ? 1 : length);
    H5Tset_strpad(t.id(), H5T_STR_NULLTERM);
    H5Tset_cset(t.id(), H5T_CSET_UTF8);
    return t;
}

} // namespace

void Handle::close() {
    if (id_ < 0) return;
    switch (H5Iget_type(id_)) {
    case H5I_FILE:
        H5Fclose(id_);
        break;
    case H5I_GROUP:
        H5Gclose(id_);
        break;
    case H5I_DATASET:
        H5Dclose(id_);
        break;
    case H5I_DATASPACE:
        H5Sclose(id_);
        break;
    case H5I_DATATYPE:
        H5Tclose(id_);
        break;
    case H5I_ATTR:
        H5Aclose(id_);
        break;
    case H5I_GENPROP_LST:
        H5Pclose(id_);
        break;
    default:
        break;
    }
    id_ = H5I_INVALID_HID;
}

void quietErrors() {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Handle createFile(const std::string& path) {
    quietErrors();
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    // Readers of any HDF5 1.8+ (h5py, MDAnalysis) must open the file.
    H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.id());
    if (f < 0) {
        if (std::filesystem::exists(path)) throw H5Error(path + ": exists; refusing to overwrite");
        throw H5Error(path + ": cannot create the file (directory missing or not writable?)");
    }
    return Handle(f);
}

Handle openFile(const std::string& path, bool writable) {
    quietErrors();
    if (!std::filesystem::exists(path)) throw H5Error(path + ": no such file");
    if (H5Fis_hdf5(path.c_str()) <= 0) throw H5Error(path + ": not an HDF5 file (or truncated)");
    hid_t f = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) throw H5Error(path + ": cannot open as HDF5 (corrupt or truncated?)");
    return Handle(f);
}

std::string fileName(hid_t loc) {
    ssize_t len = H5Fget_name(loc, nullptr, 0);
    if (len <= 0) return {};
    std::string s(static_cast<std::size_t>(len) + 1, '\0');
    H5Fget_name(loc, s.data(), s.size());
    s.resize(static_cast<std::size_t>(len));
    return s;
}

bool exists(hid_t loc, const std::string& path) {
    // Walk component by component: H5Lexists fails on a missing intermediate group.
    std::size_t pos = 0;
    while (true) {
        std::size_t next = path.find('/', pos);
        std::string prefix = path.substr(0, next);
        if (!prefix.empty() && prefix != "/") {
            if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        }
        if (next == std::string::npos) return true;
        pos = next + 1;
    }
}

Handle openGroup(hid_t loc, const std::string& path) {
    return Handle(
        check(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), loc, "missing group '" + path + "'"));
}

Handle createGroup(hid_t loc, const std::string& path) {
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
    H5Pset_create_intermediate_group(lcpl.id(), 1);
    return Handle(check(H5Gcreate2(loc, path.c_str(), lcpl.id(), H5P_DEFAULT, H5P_DEFAULT), loc,
                        "cannot create group '" + path + "'"));
}

Handle openDataset(hid_t loc, const std::string& path) {
    return Handle(
        check(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), loc, "missing dataset '" + path + "'"));
}

static void writeAttr(hid_t obj, const std::string& name, hid_t type, hid_t space,
                      const void* data) {
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
    Handle a(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), obj,
                   "cannot create attribute '" + name + "'"));
    checkStatus(H5Awrite(a.id(), type, data), obj, "cannot write attribute '" + name + "'");
}

void writeAttribute(hid_t obj, const std::string& name, const std::string& value) {
    Handle t = stringType(value.size() + 1);
    Handle s(H5Screate(H5S_SCALAR));
    writeAttr(obj, name, t.id(), s.id(), value.c_str());
}

void writeAttribute(hid_t obj, const std::string& name, double value) {
    Handle s(H5Screate(H5S_SCALAR));
    writeAttr(obj, name, H5T_NATIVE_DOUBLE, s.id(), &value);
}

void writeAttribute(hid_t obj, const std::string& name, std::int64_t value) {
    Handle s(H5Screate(H5S_SCALAR));
    writeAttr(obj, name, H5T_NATIVE_INT64, s.id(), &value);
}

void writeAttribute(hid_t obj, const std::string& name, const std::vector<int>& values) {
    hsize_t n = values.size();
    Handle s(H5Screate_simple(1, &n, nullptr));
    writeAttr(obj, name, H5T_NATIVE_INT, s.id(), values.data());
}

void writeAttribute(hid_t obj, const std::string& name, const std::vector<std::string>& values) {
    std::size_t width = 1;
    for (const auto& v : values)
        width = std::max(width, v.size() + 1);
    std::string buffer(width * values.size(), '\0');
    for (std::size_t i = 0; i < values.size(); ++i)
        buffer.replace(i * width, values[i].size(), values[i]);
    Handle t = stringType(width);
    hsize_t n = values.size();
    Handle s(H5Screate_simple(1, &n, nullptr));
    writeAttr(obj, name, t.id(), s.id(), buffer.data());
}

bool hasAttribute(hid_t obj, const std::string& name) {
    return H5Aexists(obj, name.c_str()) > 0;
}

static Handle openAttr(hid_t obj, const std::string& name) {
    return Handle(
        check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), obj, "missing attribute '" + name + "'"));
}

H5T_class_t attributeClass(hid_t obj, const std::string& name) {
    Handle a = openAttr(obj, name);
    Handle t(H5Aget_type(a.id()));
    return H5Tget_class(t.id());
}

std::string readStringAttribute(hid_t obj, const std::string& name) {
    Handle a = openAttr(obj, name);
    Handle t(H5Aget_type(a.id()));
    if (H5Tget_class(t.id()) != H5T_STRING) fail(obj, "attribute '" + name + "' is not a string");
    if (H5Tis_variable_str(t.id()) > 0) {
        char* value = nullptr;
        Handle mt(H5Tcopy(H5T_C_S1));
        H5Tset_size(mt.id(), H5T_VARIABLE);
        H5Tset_cset(mt.id(), H5Tget_cset(t.id()));
        checkStatus(H5Aread(a.id(), mt.id(), &value), obj, "cannot read attribute '" + name + "'");
        std::string s = value ? value : "";
        H5free_memory(value);
        return s;
    }
    std::size_t size = H5Tget_size(t.id());
    std::string s(size, '\0');
    checkStatus(H5Aread(a.id(), t.id(), s.data()), obj, "cannot read attribute '" + name + "'");
    s.resize(std::strlen(s.c_str()));
    return s;
}

double readDoubleAttribute(hid_t obj, const std::string& name) {
    Handle a = openAttr(obj, name);
    double v = 0.0;
    checkStatus(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), obj,
                "cannot read attribute '" + name + "' as a number");
    return v;
}

std::int64_t readIntAttribute(hid_t obj, const std::string& name) {
    Handle a = openAttr(obj, name);
    std::int64_t v = 0;
    checkStatus(H5Aread(a.id(), H5T_NATIVE_INT64, &v), obj,
                "cannot read attribute '" + name + "' as an integer");
    return v;
}

std::vector<int> readIntVectorAttribute(hid_t obj, const std::string& name) {
    Handle a = openAttr(obj, name);
    Handle s(H5Aget_space(a.id()));
    hssize_t n = H5Sget_simple_extent_npoints(s.id());
    if (n <= 0 || n > 64) fail(obj, "attribute '" + name + "' has an unexpected size");
    std::vector<int> v(static_cast<std::size_t>(n));
    checkStatus(H5Aread(a.id(), H5T_NATIVE_INT, v.data()), obj,
                "cannot read attribute '" + name + "'");
    return v;
}

std::vector<std::string> attributeNames(hid_t obj) {
    H5O_info_t info;
    checkStatus(H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS), obj, "cannot list attributes");
    std::vector<std::string> names;
    for (hsize_t k = 0; k < info.num_attrs; ++k) {
        ssize_t len =
            H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
        std::string s(static_cast<std::size_t>(len) + 1, '\0');
        H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size(),
                           H5P_DEFAULT);
        s.resize(static_cast<std::size_t>(len));
        names.push_back(s);
    }
    return names;
}

static void writeFixed(hid_t loc, const std::string& name, hid_t type, const void* data,
                       const std::vector<hsize_t>& dims) {
    Handle s(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    // One checksummed chunk: static particle data is as corruption-proof as the time series.
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    const bool empty =
        std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>()) == 0;
    if (!empty) {
        H5Pset_chunk(dcpl.id(), static_cast<int>(dims.size()), dims.data());
        H5Pset_fletcher32(dcpl.id());
        setCorruptionFill(dcpl.id(), type);
    }
    Handle d(check(H5Dcreate2(loc, name.c_str(), type, s.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                   loc, "cannot create dataset '" + name + "'"));
    if (std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>()) > 0)
        checkStatus(H5Dwrite(d.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), loc,
                    "cannot write dataset '" + name + "'");
}

void writeDataset(hid_t loc, const std::string& name, const std::vector<double>& data,
                  const std::vector<hsize_t>& dims) {
    writeFixed(loc, name, H5T_NATIVE_DOUBLE, data.data(), dims);
}
void writeDataset(hid_t loc, const std::string& name, const std::vector<std::int64_t>& data) {
    writeFixed(loc, name, H5T_NATIVE_INT64, data.data(), {data.size()});
}
void writeDataset(hid_t loc, const std::string& name, const std::vector<int>& data) {
    writeFixed(loc, name, H5T_NATIVE_INT32, data.data(), {data.size()});
}
void writeStringDataset(hid_t loc, const std::string& name, const std::string& text) {
    Handle t = stringType(text.size() + 1);
    Handle s(H5Screate(H5S_SCALAR));
    Handle d(
        check(H5Dcreate2(loc, name.c_str(), t.id(), s.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              loc, "cannot create dataset '" + name + "'"));
    checkStatus(H5Dwrite(d.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), loc,
                "cannot write dataset '" + name + "'");
}

Series Series::create(hid_t loc, const std::string& name, hid_t mem_type,
                      const std::vector<hsize_t>& tail, hsize_t chunk_rows, bool checksum) {
    Series s;
    s.mem_type_ = mem_type;
    s.tail_ = tail;
    std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows};
    for (hsize_t t : tail) {
        dims.push_back(t);
        maxdims.push_back(t);
        chunk.push_back(t == 0 ? 1 : t);
    }
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()));
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data());
    // Checksummed chunks: a corrupted file reads as an error, never as silently wrong numbers.
    if (checksum) H5Pset_fletcher32(dcpl.id());
    setCorruptionFill(dcpl.id(), mem_type);
    s.dataset_ = Handle(check(
        H5Dcreate2(loc, name.c_str(), mem_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
        loc, "cannot create dataset '" + name + "'"));
    return s;
}

Series Series::open(hid_t loc, const std::string& name, hid_t mem_type) {
    Series s;
    s.mem_type_ = mem_type;
    s.dataset_ = openDataset(loc, name);
    std::vector<hsize_t> dims = dimensions(s.dataset_.id());
    if (dims.empty()) fail(loc, "dataset '" + name + "' is not a series");
    s.rows_ = dims[0];
    s.tail_.assign(dims.begin() + 1, dims.end());
    return s;
}

Series Series::createStrings(hid_t loc, const std::string& name, std::size_t width) {
    Handle t = stringType(width);
    std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{64};
    Handle space(H5Screate_simple(1, dims.data(), maxdims.data()));
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.id(), 1, chunk.data());
    H5Pset_deflate(dcpl.id(), 4);
    H5Pset_fletcher32(dcpl.id());
    Series s;
    s.dataset_ = Handle(check(
        H5Dcreate2(loc, name.c_str(), t.id(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT), loc,
        "cannot create dataset '" + name + "'"));
    s.mem_type_ = t.id();
    s.owned_type_ = std::move(t);
    s.string_width_ = width;
    return s;
}

Series Series::openStrings(hid_t loc, const std::string& name) {
    Series s;
    s.dataset_ = openDataset(loc, name);
    Handle t(H5Dget_type(s.dataset_.id()));
    if (H5Tget_class(t.id()) != H5T_STRING || H5Tis_variable_str(t.id()) > 0)
        fail(loc, "dataset '" + name + "' is not a fixed-width string series");
    s.string_width_ = H5Tget_size(t.id());
    s.mem_type_ = t.id();
    s.owned_type_ = std::move(t);
    std::vector<hsize_t> dims = dimensions(s.dataset_.id());
    if (dims.size() != 1) fail(loc, "dataset '" + name + "' is not 1-D");
    s.rows_ = dims[0];
    return s;
}

void Series::appendString(const std::string& text) {
    if (text.size() + 1 > string_width_) {
        const std::string name = objectName(dataset_.id());
        fail(dataset_.id(), "a text of " + std::to_string(text.size()) + " bytes does not fit '" +
                                name + "', whose rows hold " + std::to_string(string_width_ - 1));
    }
    std::string row(string_width_, '\0');
    row.replace(0, text.size(), text);
    append(row.data());
}

void Series::append(const void* row) {
    appendRows(row, 1);
}

void Series::appendRows(const void* data, hsize_t rows) {
    if (rows == 0) return;
    std::vector<hsize_t> dims{rows_ + rows}, start{rows_}, count{rows};
    for (hsize_t t : tail_) {
        dims.push_back(t);
        start.push_back(0);
        count.push_back(t);
    }
    const hid_t d = dataset_.id();
    checkStatus(H5Dset_extent(d, dims.data()), d, "cannot extend dataset");
    Handle file_space(H5Dget_space(d));
    H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                        nullptr);
    Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    checkStatus(H5Dwrite(d, mem_type_, mem_space.id(), file_space.id(), H5P_DEFAULT, data), d,
                "cannot append to dataset (disk full?)");
    rows_ += rows;
}

std::vector<hsize_t> dimensions(hid_t dataset) {
    Handle s(H5Dget_space(dataset));
    int rank = H5Sget_simple_extent_ndims(s.id());
    if (rank < 0) fail(dataset, "cannot read a dataset's shape");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(s.id(), dims.data(), nullptr);
    return dims;
}

template <class T> static std::vector<T> readAll(hid_t loc, const std::string& path, hid_t type) {
    Handle d = openDataset(loc, path);
    Handle s(H5Dget_space(d.id()));
    hssize_t n = H5Sget_simple_extent_npoints(s.id());
    if (n < 0) fail(loc, "cannot read the shape of '" + path + "'");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n > 0)
        checkStatus(H5Dread(d.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), loc,
                    "cannot read dataset '" + path + "' (corrupt data or wrong type)");
    return v;
}

std::vector<double> readDoubles(hid_t loc, const std::string& path) {
    return readAll<double>(loc, path, H5T_NATIVE_DOUBLE);
}
std::vector<std::int64_t> readInts(hid_t loc, const std::string& path) {
    return readAll<std::int64_t>(loc, path, H5T_NATIVE_INT64);
}

std::string readStringDataset(hid_t loc, const std::string& path) {
    Handle d = openDataset(loc, path);
    Handle t(H5Dget_type(d.id()));
    if (H5Tget_class(t.id()) != H5T_STRING) fail(loc, "dataset '" + path + "' is not a string");
    std::string s(H5Tget_size(t.id()), '\0');
    checkStatus(H5Dread(d.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()), loc,
                "cannot read dataset '" + path + "'");
    s.resize(std::strlen(s.c_str()));
    return s;
}

template <class T>
static void readRowsInto(hid_t loc, const std::string& path, hsize_t first, hsize_t rows,
                         hid_t type, std::vector<T>& into) {
    Handle d = openDataset(loc, path);
    std::vector<hsize_t> dims = dimensions(d.id());
    if (dims.empty() || first + rows > dims[0])
        fail(loc, "dataset '" + path + "' has no rows " + std::to_string(first) + ".." +
                      std::to_string(first + rows));
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = first;
    count[0] = rows;
    std::size_t n = rows;
    for (std::size_t k = 1; k < dims.size(); ++k)
        n *= dims[k];
    into.resize(n);
    if (n == 0) return;
    Handle fs(H5Dget_space(d.id()));
    H5Sselect_hyperslab(fs.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    Handle ms(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    checkStatus(H5Dread(d.id(), type, ms.id(), fs.id(), H5P_DEFAULT, into.data()), loc,
                "cannot read rows of '" + path + "' (corrupt data?)");
}

template <class T>
static std::vector<T> readRows(hid_t loc, const std::string& path, hsize_t first, hsize_t rows,
                               hid_t type) {
    std::vector<T> v;
    readRowsInto(loc, path, first, rows, type, v);
    return v;
}

std::vector<double> readDoubleRows(hid_t loc, const std::string& path, hsize_t first,
                                   hsize_t count) {
    return readRows<double>(loc, path, first, count, H5T_NATIVE_DOUBLE);
}
std::vector<std::int64_t> readIntRows(hid_t loc, const std::string& path, hsize_t first,
                                      hsize_t count) {
    return readRows<std::int64_t>(loc, path, first, count, H5T_NATIVE_INT64);
}
void readDoubleRowsInto(hid_t loc, const std::string& path, hsize_t first, hsize_t count,
                        std::vector<double>& into) {
    readRowsInto(loc, path, first, count, H5T_NATIVE_DOUBLE, into);
}
void readIntRowsInto(hid_t loc, const std::string& path, hsize_t first, hsize_t count,
                     std::vector<std::int64_t>& into) {
    readRowsInto(loc, path, first, count, H5T_NATIVE_INT64, into);
}

std::vector<std::string> readStrings(hid_t loc, const std::string& path) {
    Handle d = openDataset(loc, path);
    Handle t(H5Dget_type(d.id()));
    if (H5Tget_class(t.id()) != H5T_STRING)
        fail(loc, "dataset '" + path + "' is not a string series");
    std::vector<hsize_t> dims = dimensions(d.id());
    if (dims.size() != 1) fail(loc, "dataset '" + path + "' is not 1-D");
    std::vector<std::string> out;
    if (dims[0] == 0) return out;
    if (H5Tis_variable_str(t.id()) > 0) {
        Handle mt(H5Tcopy(H5T_C_S1));
        H5Tset_size(mt.id(), H5T_VARIABLE);
        H5Tset_cset(mt.id(), H5Tget_cset(t.id()));
        std::vector<char*> raw(dims[0], nullptr);
        checkStatus(H5Dread(d.id(), mt.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), loc,
                    "cannot read strings of '" + path + "'");
        for (char* c : raw) {
            out.emplace_back(c ? c : "");
            H5free_memory(c);
        }
    } else {
        const std::size_t width = H5Tget_size(t.id());
        std::string buffer(width * dims[0], '\0');
        checkStatus(H5Dread(d.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), loc,
                    "cannot read strings of '" + path + "'");
        for (hsize_t k = 0; k < dims[0]; ++k)
            out.emplace_back(buffer.c_str() + k * width);
    }
    return out;
}

std::string readStringRow(hid_t loc, const std::string& path, hsize_t row) {
    Handle d = openDataset(loc, path);
    Handle t(H5Dget_type(d.id()));
    if (H5Tget_class(t.id()) != H5T_STRING || H5Tis_variable_str(t.id()) > 0)
        fail(loc, "dataset '" + path + "' is not a fixed-width string series");
    std::vector<hsize_t> dims = dimensions(d.id());
    if (dims.size() != 1 || row >= dims[0])
        fail(loc, "dataset '" + path + "' has no row " + std::to_string(row));
    const std::size_t width = H5Tget_size(t.id());
    hsize_t start = row, count = 1;
    Handle fs(H5Dget_space(d.id()));
    H5Sselect_hyperslab(fs.id(), H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    Handle ms(H5Screate_simple(1, &count, nullptr));
    std::string buffer(width + 1, '\0');
    checkStatus(H5Dread(d.id(), t.id(), ms.id(), fs.id(), H5P_DEFAULT, buffer.data()), loc,
                "cannot read row " + std::to_string(row) + " of '" + path + "'");
    return std::string(buffer.c_str());
}

std::vector<double> readDoubleRow(hid_t loc, const std::string& path, hsize_t row) {
    Handle d = openDataset(loc, path);
    std::vector<hsize_t> dims = dimensions(d.id());
    if (dims.empty() || row >= dims[0])
        fail(loc, "dataset '" + path + "' has no row " + std::to_string(row));
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = row;
    count[0] = 1;
    Handle fs(H5Dget_space(d.id()));
    H5Sselect_hyperslab(fs.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    Handle ms(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    std::size_t n = 1;
    for (std::size_t k = 1; k < dims.size(); ++k)
        n *= dims[k];
    std::vector<double> v(n);
    checkStatus(H5Dread(d.id(), H5T_NATIVE_DOUBLE, ms.id(), fs.id(), H5P_DEFAULT, v.data()), loc,
                "cannot read row " + std::to_string(row) + " of '" + path + "'");
    return v;
}

} // namespace dem::h5

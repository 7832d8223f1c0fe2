#pragma once
// A thin RAII layer over the HDF5 C API: handles that close themselves, attributes, extendible
// datasets that grow by one leading row at a time, and whole-dataset reads. Every failure throws
// H5Error with the file and object named; the HDF5 library's own error printing is switched off.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem::h5 {

class H5Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Owns one hid_t; closes it with the function that matches its kind.
class Handle {
public:
    Handle() = default;
    explicit Handle(hid_t id) : id_(id) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            close();
            id_ = o.id_;
            o.id_ = H5I_INVALID_HID;
        }
        return *this;
    }
    ~Handle() { close(); }
    hid_t id() const { return id_; }
    bool valid() const { return id_ >= 0; }
    void close();

private:
    hid_t id_ = H5I_INVALID_HID;
};

/// Silence the library's error stack printing once per process.
void quietErrors();

Handle createFile(const std::string& path); ///< fails if the file exists
Handle openFile(const std::string& path, bool writable);
std::string fileName(hid_t loc);

bool exists(hid_t loc, const std::string& path);
Handle openGroup(hid_t loc, const std::string& path);
/// Creates missing intermediate groups.
Handle createGroup(hid_t loc, const std::string& path);
Handle openDataset(hid_t loc, const std::string& path);

// Attributes (scalar or 1-D) on any object.
void writeAttribute(hid_t obj, const std::string& name, const std::string& value);
void writeAttribute(hid_t obj, const std::string& name, double value);
void writeAttribute(hid_t obj, const std::string& name, std::int64_t value);
void writeAttribute(hid_t obj, const std::string& name, const std::vector<int>& values);
void writeAttribute(hid_t obj, const std::string& name, const std::vector<std::string>& values);
bool hasAttribute(hid_t obj, const std::string& name);
std::string readStringAttribute(hid_t obj, const std::string& name);
double readDoubleAttribute(hid_t obj, const std::string& name);
std::int64_t readIntAttribute(hid_t obj, const std::string& name);
std::vector<int> readIntVectorAttribute(hid_t obj, const std::string& name);
/// Class of an attribute's type: H5T_STRING, H5T_FLOAT, H5T_INTEGER.
H5T_class_t attributeClass(hid_t obj, const std::string& name);
std::vector<std::string> attributeNames(hid_t obj);

// Fixed-size datasets.
void writeDataset(hid_t loc, const std::string& name, const std::vector<double>& data,
                  const std::vector<hsize_t>& dims);
void writeDataset(hid_t loc, const std::string& name, const std::vector<std::int64_t>& data);
void writeDataset(hid_t loc, const std::string& name, const std::vector<int>& data);
void writeStringDataset(hid_t loc, const std::string& name, const std::string& text);

/// A dataset whose first dimension grows; `tail` are the fixed trailing dimensions.
class Series {
public:
    Series() = default;
    static Series create(hid_t loc, const std::string& name, hid_t mem_type,
                         const std::vector<hsize_t>& tail, hsize_t chunk_rows,
                         bool checksum = true);
    static Series open(hid_t loc, const std::string& name, hid_t mem_type);
    /// A 1-D series of fixed-width UTF-8 strings (NUL-terminated, at most width - 1 bytes each),
    /// compressed and checksummed like every other series. (Variable-length strings cannot carry
    /// a checksum, and a corrupted global heap can hang the HDF5 library.)
    static Series createStrings(hid_t loc, const std::string& name, std::size_t width);
    static Series openStrings(hid_t loc, const std::string& name);
    /// Append one row of prod(tail) elements.
    void append(const void* row);
    /// Throws H5Error naming the series when `text` is longer than width - 1 bytes: a stored text
    /// is whole or not stored (a cut JSON text would no longer parse).
    void appendString(const std::string& text);
    /// Bytes a string row holds, the terminating NUL included (0 for a numeric series).
    std::size_t stringWidth() const { return string_width_; }
    /// Append `rows` rows at once (contiguous).
    void appendRows(const void* data, hsize_t rows);
    hsize_t rows() const { return rows_; }
    hid_t id() const { return dataset_.id(); }

private:
    Handle dataset_;
    Handle owned_type_; ///< the string type, when this series owns one
    std::size_t string_width_ = 0;
    hid_t mem_type_ = H5I_INVALID_HID;
    std::vector<hsize_t> tail_;
    hsize_t rows_ = 0;
};

std::vector<hsize_t> dimensions(hid_t dataset);
std::vector<double> readDoubles(hid_t loc, const std::string& path);
std::vector<std::int64_t> readInts(hid_t loc, const std::string& path);
std::string readStringDataset(hid_t loc, const std::string& path);
/// One leading-dimension row of a double dataset (shape [rows, ...]).
std::vector<double> readDoubleRow(hid_t loc, const std::string& path, hsize_t row);
/// Rows [first, first + count) of a dataset, as doubles or int64.
std::vector<double> readDoubleRows(hid_t loc, const std::string& path, hsize_t first,
                                   hsize_t count);
std::vector<std::int64_t> readIntRows(hid_t loc, const std::string& path, hsize_t first,
                                      hsize_t count);
/// The same into a caller's buffer (resized; its capacity reused, so a loop over frames does not
/// allocate and fault in fresh pages for every row).
void readDoubleRowsInto(hid_t loc, const std::string& path, hsize_t first, hsize_t count,
                        std::vector<double>& into);
void readIntRowsInto(hid_t loc, const std::string& path, hsize_t first, hsize_t count,
                     std::vector<std::int64_t>& into);
/// Every element of a 1-D string dataset (fixed or variable length).
std::vector<std::string> readStrings(hid_t loc, const std::string& path);
/// Element `row` of a 1-D fixed-width string dataset, reading that row alone.
std::string readStringRow(hid_t loc, const std::string& path, hsize_t row);

} // namespace dem::h5

#pragma once
// The run-file schema's version and fixed names (schemas/run-file.md). Minor versions only add:
// a reader of this major version reads every file of it, and frozen samples of each minor version
// (tests/data) are read forever.
namespace dem {

inline constexpr int kSchemaMajor = 1;
/// The newest minor this code reads and writes.
inline constexpr int kSchemaMinor = 6;
/// A file declares the earliest minor whose layout describes it (as HDF5 writes the earliest
/// format that can express an object). Every file this code starts stores its frames' pairs
/// (1.5) and /parameters@shear-start (1.6); a file of an older minor continued by a restart keeps
/// its minor and layout.
inline constexpr int kRunMinor = 6;
inline constexpr int kPreparationMinor = 6;
/// The first minor whose frames carry their interacting pairs (/pairs).
inline constexpr int kPairsMinor = 5;
/// The H5MD particle group every frame element lives under.
inline constexpr const char* kParticleGroup = "/particles/all";
/// 1.4: the relaxation checkpoints of a preparation that was interrupted or ran long.
inline constexpr const char* kPreparationGroup = "/preparation";

struct SchemaVersion {
    int major = 0;
    int minor = 0;
};

} // namespace dem

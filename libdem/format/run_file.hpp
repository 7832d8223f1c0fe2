#pragma once
// The run file (schemas/run-file.md): the writer, the reader and the plain records they exchange.
#include "libdem/format/records.hpp"
#include "libdem/format/run_file_reader.hpp"
#include "libdem/format/run_file_writer.hpp"
#include "libdem/format/schema.hpp"

// Delimited-text point clouds: XYZ, CSV, PTS (Leica), ASC, TXT.
//
// Reading (ReadText): lines of numbers separated by commas, semicolons, tabs
// or runs of blanks (detected from the first data line: ';' beats ',' beats
// tab beats blanks; ReadOptions::text.delimiter forces one). Lines starting
// with '#' or '//' are comments. The column mapping comes from, in order:
// ReadOptions::text.columns; a header line of names (a non-numeric first
// line, or a "//X,Y,Z,..." comment right before the data as CloudCompare
// writes it); the column count: 3 = x y z, 4 = x y z intensity,
// 6 = x y z r g b, 7 = x y z intensity r g b (the PTS order), 9 = x y z r g b
// nx ny nz (CloudCompare's export order: colours before normals); any other
// count is an error asking for a mapping. text_columns.h lists the names.
// PTS: a line holding a single integer is a point count for the block that
// follows (Leica files may hold several blocks); the count is checked.
// Colours: 0-255 values are 8 bit and stored as v * 257 in the cloud's 16-bit
// colours; when any colour value exceeds 255 the file is taken as 16 bit.
// Coordinates are parsed as doubles (std::from_chars: locale-free, leading
// '+' and exponents accepted) and stored through LocalFrameBuilder.
//
// Writing (WriteText): columns from WriteOptions::text.columns, else by
// extension: .csv = comma-separated with a header line; .pts = count line,
// then x y z intensity [r g b]; otherwise blank-separated x y z and every
// present channel, with a header line when the columns are not one of the
// count rules above. Numbers use the shortest representation that parses
// back to the same double/float (std::to_chars), so round trips are exact.
// Colours are written 0-255 when every value is a multiple of 257 (they
// came from 8 bit), else as the 16-bit values.
#pragma once

#include <string>

#include "core/io/base/read_options.h"

namespace asbuilt::io {

Result<ReadResult> ReadText(const std::string& path, const ReadOptions& options = {});
Status WriteText(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

}  // namespace asbuilt::io

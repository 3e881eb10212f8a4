// Cross-sections of the prismatic objects, as counter-clockwise rings in the
// section plane (u across, v up). Each function documents where its (0, 0)
// lies, so builders can place the solid.
#pragma once

#include "core/synth/polygon2d.h"

namespace asbuilt::synth {

// Rolled I/H section without root fillets, centred on (0, 0): depth along
// v, flange width along u. 12 vertices, 4 re-entrant corners.
Ring2d ISection(double depth, double flange_width, double web_thickness, double flange_thickness);
// Rectangle [-width/2, width/2] x [0, height].
Ring2d RectangleSection(double width, double height);
// Trapezoid with its bottom (width bottom_width) centred on (0, 0) and top
// width top_width at height `height` (precast girders, tapered walls).
Ring2d TrapezoidSection(double bottom_width, double top_width, double height);
// Inverted-T bent cap: a stem of stem_width x height standing on a base of
// base_width x ledge_height, i.e. ledges (corbels) on both sides that carry
// the girders. Bottom centred on (0, 0); 8 vertices, 2 re-entrant corners.
Ring2d InvertedTeeSection(double base_width, double ledge_height, double stem_width, double height);
// Hammerhead pier cap elevation: a top of `top_length`, cantilevers
// tapering from end_height at the tips down to a soffit of bottom_length at
// full height `height`, and a corbel seat (notch) of seat_width x seat_depth
// cut into the top at each end (seat_depth < end_height). Bottom centred on
// (0, 0); 10 vertices,
// 2 re-entrant corners (the inner corners of the seats).
Ring2d HammerheadSection(double top_length, double bottom_length, double height, double end_height,
                         double seat_width, double seat_depth);

}  // namespace asbuilt::synth

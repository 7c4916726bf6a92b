#pragma once
/// The assembly order of a kit: the part to start with and, step by step, the part to glue next
/// so that it always meets parts already built along at least one seam. Computed from the part
/// adjacency only (parts' areas and centroids, seams' lengths); deterministic.
///
/// Rules, in order of priority (details at the top of assembly.cpp):
/// - start from a large central part (area ≥ half the largest, nearest the area-weighted centre);
/// - grow along seams: next is the part glued to the built ones along the longest total seam
///   length, then the larger, then the lower id;
/// - "closing" parts (two or more built neighbours and none left unbuilt: they close a ring or
///   fill a hole) and small parts (under `small_part` of the total area) come after every other
///   candidate;
/// - a model of several connected pieces is built one piece after the other, the piece with the
///   largest part first; the first step of each piece glues to nothing (`starts_piece`).

#include <vector>

#include "papercraft/core/mesh.hpp"

namespace papercraft {

struct AssemblyPart {
    int id = -1;                   ///< part id, ≥ 0, unique
    double area = 0.0;             ///< 3D area, ≥ 0 (any unit, the same for every part)
    Vec3 centroid = Vec3::Zero();  ///< area centroid, model units
};

struct AssemblySeam {
    int id = -1;          ///< seam id (printed on the pages as `s<id>`)
    int part_a = -1;      ///< ≥ 0
    int part_b = -1;      ///< −1: along the mesh border (ignored); equal to part_a: ignored
    double length = 0.0;  ///< ≥ 0
};

struct AssemblyInput {
    std::vector<AssemblyPart> parts;
    std::vector<AssemblySeam> seams;
};

struct AssemblyOptions {
    /// A part whose area is under this fraction of the total is glued after the larger
    /// candidates. [0, 1).
    double small_part = 0.01;

    /// Throws InvalidOptionError.
    void validate() const;
};

/// One step: glue `part` to the parts built before it.
struct AssemblyStep {
    int step = 0;  ///< 1-based
    int part = -1;
    std::vector<int> glue_to;   ///< earlier parts it shares a seam with, ascending
    std::vector<int> seams;     ///< the seams it is glued along at this step, ascending
    double glued_length = 0.0;  ///< total length of those seams
    bool starts_piece = false;  ///< first part of a connected piece (glue_to is empty)
    bool closes = false;        ///< every neighbour was already built (closes a ring or hole)
};

struct AssemblyOrder {
    std::vector<AssemblyStep> steps;  ///< one per part, in gluing order
    int pieces = 0;                   ///< connected pieces of the part adjacency
    /// step_of(id): the 1-based step of a part id; 0 for an id not in the input.
    int step_of(int part) const;
    std::vector<int> step_by_id;  ///< indexed by part id
};

/// Orders the parts. Throws InvalidInputError for duplicate or negative part ids, a seam naming
/// an unknown part, or a negative area or length; InvalidOptionError.
AssemblyOrder plan_assembly(const AssemblyInput& input, const AssemblyOptions& options = {});

}  // namespace papercraft

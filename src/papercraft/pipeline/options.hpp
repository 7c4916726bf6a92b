#pragma once
/// Options of a whole papercraft run (DESIGN §11), with their parsing from the user's words
/// ("200mm", "a4", "210x297") and their validation.

#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "papercraft/core/progress.hpp"

namespace papercraft {

/// A sheet of paper in millimetres (portrait: width ≤ height is not required).
struct PaperSize {
    std::string name = "a4";  ///< "a4", "letter", "a3" or "WxH" as given
    double width_mm = 210.0;
    double height_mm = 297.0;
};

enum class Instructions { Front, Back };
enum class SymmetryMode { Off, Auto };

/// Output formats that can be asked for with --formats.
inline const std::set<std::string>& known_formats() {
    static const std::set<std::string> formats = {"pdf", "svg", "png", "obj", "glb", "ply"};
    return formats;
}

struct PipelineOptions {
    std::filesystem::path input;       ///< mesh file (OBJ, OFF, PLY, STL)
    std::filesystem::path output_dir;  ///< empty: ./<input stem>-papercraft/

    double max_error = 0.05;  ///< bound on every part's largest vertex distance, fraction of L, (0, 1]
    double lambda = 5.0;      ///< normal weight λ of eq. 5, ≥ 0
    int parts = 0;            ///< target part count, 0 = as few as the bound allows
    double size_mm = 200.0;   ///< printed length of the model's longest side, mm, > 0
    PaperSize paper;          ///< page size
    double margin_mm = 10.0;     ///< page margin, mm, ≥ 0 and < half the shorter page side
    double tab_width_mm = 6.0;   ///< glue tab width, mm, (0, 50]
    /// Clearance between parts (with their tabs) on a page, mm, [0, 20]. 1 mm leaves a strip
    /// to cut through between two cut lines; the default was 2 mm until session 23, when the
    /// 20 shared kits took 58 sheets instead of 56 (stanford-bunny and truck one more each).
    double gap_mm = 1.0;
    /// Connected components of the mesh whose bounding box's longest side prints shorter than
    /// this, mm, are left out of the kit (counted in the report): nobody builds a paper part
    /// that small. 0 keeps every component. [0, 1000]. Never all of them: the largest stays.
    double min_component_mm = 3.0;
    /// A part too big for the page is split on its own surface (a seam between the pieces)
    /// until every piece fits, instead of the run failing with exit 4.
    bool split_large = false;
    Instructions instructions = Instructions::Front;  ///< where numbers are printed
    SymmetryMode symmetry = SymmetryMode::Off;        ///< reflection-symmetry preprocessing
    /// --symmetry auto accepts a plane when the Hausdorff distance between the surface and its
    /// reflection is at most this fraction of L, (0, 1]; unset: half of max_error
    std::optional<double> symmetry_tolerance;
    int components = 0;          ///< meaningful components: 0 off, −1 auto, N > 0 exactly N
    long long max_faces = 5'000'000;  ///< refuse larger meshes (advice: decimate), > 0
    int threads = 0;             ///< worker threads, 0 = all cores
    unsigned seed = 1;           ///< seed of every randomised step (results are deterministic)
    std::set<std::string> formats = {"pdf", "svg", "obj", "ply"};  ///< outputs to write
    double weld_tolerance = 1e-6;  ///< repair: merge vertices closer than this fraction of L

    ProgressCallback progress;  ///< optional progress/cancellation callback

    /// Throws InvalidOptionError naming the option and its valid range.
    void validate() const;
    /// The symmetry tolerance after defaulting.
    double effective_symmetry_tolerance() const { return symmetry_tolerance.value_or(0.5 * max_error); }
    /// The output folder after defaulting.
    std::filesystem::path effective_output_dir() const;
};

/// Parses a length with a unit: "200mm", "20cm", "8in", "200" (mm). Returns millimetres.
/// Throws InvalidOptionError whose message starts with `option`.
double parse_length_mm(const std::string& text, const std::string& option = "length");
/// Parses "a4", "a3", "letter" (case-insensitive) or "WxH" (mm, or with units: "8.5inx11in").
/// Throws InvalidOptionError.
PaperSize parse_paper(const std::string& text);
/// Parses "auto", "off" or a positive count for --components (auto = −1, off = 0).
int parse_components(const std::string& text);
/// Parses a comma-separated list of known formats (possibly empty: validate() refuses that).
/// Throws InvalidOptionError.
std::set<std::string> parse_formats(const std::string& text);

}  // namespace papercraft

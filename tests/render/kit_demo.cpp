// Writes a sample kit (a lamp of a cylinder, a cone frustum and two discs, plus an icosahedron)
// to a folder, and prints the layout's metrics: for looking at the pages and timing the layout.
//   kit_demo OUTDIR [--back] [--scale MM_PER_UNIT] [--copies N] [--jigsaw]
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "papercraft/core/resources.hpp"
#include "papercraft/render/pages.hpp"
#include "support/flat_shapes.hpp"

int main(int argc, char** argv) {
    using namespace papercraft;
    if (argc < 2) {
        std::fprintf(stderr,
                     "usage: kit_demo OUTDIR [--back] [--scale MM_PER_UNIT] [--copies N]\n");
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    LayoutOptions o;
    o.scale_mm_per_unit = 60.0;
    int copies = 1;
    bool jig = false;
    for (int k = 2; k < argc; ++k) {
        if (!std::strcmp(argv[k], "--back"))
            o.instructions = InstructionSide::Back;
        else if (!std::strcmp(argv[k], "--scale") && k + 1 < argc)
            o.scale_mm_per_unit = std::stod(argv[++k]);
        else if (!std::strcmp(argv[k], "--copies") && k + 1 < argc)
            copies = std::stoi(argv[++k]);
        else if (!std::strcmp(argv[k], "--jigsaw"))
            jig = true;
    }
    LayoutInput in;
    for (int c = 0; c < copies; ++c) {
        if (jig) {
            test::append_input(in, test::jigsaw());
            continue;
        }
        test::append_input(in, test::lamp_kit());
        test::append_input(in, test::icosahedron_net(0.6));
    }
    const Stopwatch clock;
    const LayoutResult L = lay_out(in, o);
    const double t_layout = clock.seconds();
    if (L.status != LayoutStatus::Ok) {
        std::fprintf(stderr, "%s\n", L.message.c_str());
        return 4;
    }
    const Stopwatch wclock;
    write_pdf(dir / "kit.pdf", L);
    for (int p = 0; p < pdf_page_count(L); ++p) {
        write_page_svg(dir / page_file_name("kit", p, "svg"), L, p);
        write_page_png(dir / page_file_name("kit", p, "png"), L, p);
    }
    write_layout_json(dir / "layout.json", L);
    const LayoutMetrics& m = L.metrics;
    std::printf("parts %zu  sheets %d  overlaps %d  outside %d  paper_used %.3f\n", in.parts.size(),
                m.pages, m.overlaps, m.outside_margins, m.paper_used);
    std::printf(
        "tabs %d (trapezoids %d, shortened %d, dropped %d)  labels %d placed, %d skipped, %d "
        "shrunk\n",
        m.tabs, m.tab_pieces, m.tabs_shortened, m.tabs_dropped, m.labels_placed, m.labels_skipped,
        m.labels_shrunk);
    std::printf("layout %.3f s  writing %.3f s\n", t_layout, wclock.seconds());
    for (const TabIssue& t : L.tab_issues) std::printf("  tab: %s\n", t.reason.c_str());
    for (const std::string& p : check_layout(L).problems) std::printf("  check: %s\n", p.c_str());
    return 0;
}

// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Command-line options of qiso, and the options of the package's pipeline they give.

#ifndef QISO_OPTIONS_H
#define QISO_OPTIONS_H

#include <CGAL/Quasiisothermic_layout/Quasiisothermic_mesh_layout.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace qiso {

/// A command-line mistake: reported with the usage hint and exit code 2.
struct Usage_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

using Stage = CGAL::Quasiisothermic_layout::Pipeline_stage;
using CGAL::Quasiisothermic_layout::stage_name;

struct Options
{
  std::string input;            // empty: the bundled mesh
  std::string output_directory = "qiso-out";
  Stage last_stage = Stage::optimize;
  std::string curvature = "auto"; // auto | jet | normal-cycle
  double radius = 0;            // neighbourhood radius in mean edge lengths; 0: automatic
  std::string cones = "auto";   // auto | none | FILE
  std::string cone_placement = "umbilic"; // umbilic | vertex: where automatic cones go
  double spacing = 0;           // grid spacing in mean edge lengths; 0: default
  long quads = 0;               // approximate face count; 0: use spacing
  std::string border = "straight"; // straight | exact: how the remesh closes the border cells
  std::string incircles = "inner"; // inner | all: the faces the S-isothermic optimisation gives touching incircles
  int threads = 0;              // 0: all cores
  bool quiet = false;
  bool help = false;
  bool version = false;
};

inline const char* usage_text()
{
  return "usage: qiso [INPUT] [-o OUTDIR] [--stage curvature|layout|remesh|optimize]\n"
         "            [--curvature auto|jet|normal-cycle] [--radius R] [--cones auto|none|FILE]\n"
         "            [--cone-placement umbilic|vertex] [--spacing H | --quads N]\n"
         "            [--border straight|exact] [--incircles inner|all] [--threads N] [--quiet]\n"
         "\n"
         "Curvature-aligned quad layout and S-isothermic optimisation of a triangulated surface\n"
         "of any genus: a disk, a surface with holes, a closed one or one with handles, in one or\n"
         "more pieces.\n"
         "INPUT is an OFF, OBJ, PLY or STL mesh; without it qiso runs on its bundled roof mesh.\n"
         "\n"
         "  -o, --output OUTDIR   output directory (default qiso-out)\n"
         "  --stage S             stop after stage S (default: the whole pipeline)\n"
         "  --curvature M         principal curvature estimator (default auto: adaptive jet fit)\n"
         "  --radius R            estimator neighbourhood in mean edge lengths (default: adaptive)\n"
         "  --cones C             cone singularities: auto (default), none, or a file of lines\n"
         "                        'vertex_index curvature_over_pi'\n"
         "  --cone-placement P    automatic cones at their located umbilics, on a vertex\n"
         "                        inserted there (umbilic, default), or at the nearest vertex\n"
         "  --spacing H           quad grid spacing in mean input edge lengths\n"
         "  --quads N             approximate number of quads (instead of --spacing)\n"
         "  --border B            border panels: straight (default; chords between the grid\n"
         "                        lines' crossings) or exact (following every boundary vertex)\n"
         "  --incircles F         faces with touching incircles: inner (default; the border\n"
         "                        panels are only made planar) or all\n"
         "  --threads N           worker threads (default: all cores, and one for the BLAS\n"
         "                        unless OPENBLAS_NUM_THREADS is set)\n"
         "  --quiet               no progress on stderr\n"
         "  -h, --help            this text\n"
         "  --version             the version\n";
}

namespace internal {

inline double parse_positive_number(const std::string& option, const std::string& text)
{
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if(text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value) || value <= 0)
    throw Usage_error(option + " needs a positive number, got '" + text + "'");
  return value;
}

inline long parse_positive_integer(const std::string& option, const std::string& text)
{
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if(text.empty() || *end != '\0' || errno == ERANGE || value <= 0)
    throw Usage_error(option + " needs a positive integer, got '" + text + "'");
  return value;
}

} // namespace internal

inline Options parse_options(const std::vector<std::string>& args)
{
  Options o;
  bool have_input = false;
  for(std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if(i + 1 >= args.size()) throw Usage_error(a + " needs a value");
      return args[++i];
    };
    if(a == "-h" || a == "--help") o.help = true;
    else if(a == "--version") o.version = true;
    else if(a == "-o" || a == "--output") o.output_directory = value();
    else if(a == "--stage")
    {
      const std::string& s = value();
      if(s == "curvature") o.last_stage = Stage::curvature;
      else if(s == "layout") o.last_stage = Stage::layout;
      else if(s == "remesh") o.last_stage = Stage::remesh;
      else if(s == "optimize" || s == "all") o.last_stage = Stage::optimize;
      else throw Usage_error("unknown stage '" + s + "' (curvature, layout, remesh or optimize)");
    }
    else if(a == "--curvature")
    {
      o.curvature = value();
      if(o.curvature != "auto" && o.curvature != "jet" && o.curvature != "normal-cycle")
        throw Usage_error("unknown curvature estimator '" + o.curvature + "' (auto, jet or normal-cycle)");
    }
    else if(a == "--radius") o.radius = internal::parse_positive_number(a, value());
    else if(a == "--cones") o.cones = value();
    else if(a == "--cone-placement")
    {
      o.cone_placement = value();
      if(o.cone_placement != "umbilic" && o.cone_placement != "vertex")
        throw Usage_error("unknown cone placement '" + o.cone_placement + "' (umbilic or vertex)");
    }
    else if(a == "--spacing") o.spacing = internal::parse_positive_number(a, value());
    else if(a == "--quads") o.quads = internal::parse_positive_integer(a, value());
    else if(a == "--border")
    {
      o.border = value();
      if(o.border != "straight" && o.border != "exact")
        throw Usage_error("unknown border panels '" + o.border + "' (straight or exact)");
    }
    else if(a == "--incircles")
    {
      o.incircles = value();
      if(o.incircles != "inner" && o.incircles != "all")
        throw Usage_error("unknown incircle faces '" + o.incircles + "' (inner or all)");
    }
    else if(a == "--threads") o.threads = int(internal::parse_positive_integer(a, value()));
    else if(a == "--quiet" || a == "-q") o.quiet = true;
    else if(!a.empty() && a[0] == '-' && a != "-") throw Usage_error("unknown option '" + a + "'");
    else
    {
      if(have_input) throw Usage_error("more than one input mesh given ('" + o.input + "' and '" + a + "')");
      o.input = a;
      have_input = true;
    }
  }
  if(o.spacing > 0 && o.quads > 0) throw Usage_error("--spacing and --quads exclude each other");
  if(o.output_directory.empty()) throw Usage_error("-o needs a directory name");
  return o;
}

/// The options of the package's pipeline that the command line gives.
inline CGAL::Quasiisothermic_layout::Quasiisothermic_layout_options layout_options(const Options& o)
{
  namespace QL = CGAL::Quasiisothermic_layout;
  QL::Quasiisothermic_layout_options l;
  l.last_stage = o.last_stage;
  l.curvature.method = o.curvature == "jet"            ? QL::Principal_curvature_method::jet_fitting
                       : o.curvature == "normal-cycle" ? QL::Principal_curvature_method::normal_cycle
                                                       : QL::Principal_curvature_method::adaptive_jet_fitting;
  l.curvature.radius = o.radius;
  l.cones = o.cones == "auto" ? QL::Cone_choice::automatic : o.cones == "none" ? QL::Cone_choice::none : QL::Cone_choice::given;
  l.cone_placement = o.cone_placement == "vertex" ? QL::Cone_placement::nearest_vertex : QL::Cone_placement::umbilic;
  l.grid.spacing_in_mean_edge_lengths = o.spacing;
  l.grid.cells = o.quads > 0 ? std::size_t(o.quads) : 0;
  l.quad_extraction.border = o.border == "exact" ? QL::Border_panels::exact : QL::Border_panels::straight;
  l.s_isothermic.incircle_faces = o.incircles == "all" ? QL::Incircle_faces::all : QL::Incircle_faces::inner;
  return l;
}

} // namespace qiso

#endif // QISO_OPTIONS_H

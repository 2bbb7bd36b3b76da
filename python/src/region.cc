// python/src/region.cc — nusselt.Region: hemisphere/boolean.h's regions seen from a centre x,
// in the closed hemisphere of a normal n.
//
// A Region value is (x, n, hemisphere::Region). Every operation takes its operands' common x and
// n (they must be equal, exactly) and returns a Region with the same x and n, so a chain of
// operations never mixes centres. The boundary model, validity and the regularised results are
// boolean.h's; the docstrings below carry its contracts.
//
// Never a crash: the operations' precondition is valid operands in one closed hemisphere.
// Regions built from points are checked exactly (IsValid with n) when built, unless the caller
// asks for check=False, in which case the first operation or measurement checks them; results
// of operations are valid by boolean.h's contract.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <utility>
#include <vector>

#include "bind.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::python {
namespace {

namespace hs = nusselt::hemisphere;
using namespace nb::literals;

struct PyRegion {
  Vec3 x{0.0};
  Vec3 n{0.0, 0.0, 1.0};
  hs::Region region;
  bool checked = false;  // IsValid(x, region, n) is known to hold

  // Throws kDegenerateInput with IsValid's reason unless the region is valid (once).
  void RequireValid(const char* function) {
    if (checked) return;
    std::string why;
    if (!hs::IsValid(x, region, &why, &n)) {
      throw Error(ErrorCode::kDegenerateInput,
                  std::string(function) + ": the region is not valid: " + why);
    }
    checked = true;
  }
};

// obj as float64 numpy array, or kPrecondition naming `what` when its shape is not `want`
// (want_rows < 0: any number of rows of 3; else the shape (3,)).
nb::object AsFloat64(nb::handle obj, const std::string& what, bool rows_of_3) {
  nb::module_ np = nb::module_::import_("numpy");
  nb::object a = np.attr("asarray")(obj, "dtype"_a = "float64");
  const nb::tuple shape = nb::cast<nb::tuple>(a.attr("shape"));
  const bool ok = rows_of_3 ? (shape.size() == 2 && nb::cast<std::size_t>(shape[1]) == 3)
                            : (shape.size() == 1 && nb::cast<std::size_t>(shape[0]) == 3);
  if (!ok) {
    throw Error(ErrorCode::kPrecondition, what + " has shape " +
                                              nb::cast<std::string>(nb::str(shape)) +
                                              ", expected " + (rows_of_3 ? "(k, 3)" : "(3,)"));
  }
  return a;
}

Vec3 AsVec3(nb::handle obj, const std::string& what) {
  nb::object a = AsFloat64(obj, "Region: " + what, false);
  nb::ndarray<const double, nb::shape<3>, nb::device::cpu> v =
      nb::cast<nb::ndarray<const double, nb::shape<3>, nb::device::cpu>>(a);
  const Vec3 p(v(0), v(1), v(2));
  if (!robust::IsFinite(p)) {
    throw Error(ErrorCode::kNonFiniteInput,
                "Region: argument " + what + ": non-finite coordinate " + FormatVec(p));
  }
  return p;
}

PyRegion MakeRegion(nb::handle loops, nb::handle x, nb::handle n, bool check) {
  PyRegion out;
  out.x = AsVec3(x, "x");
  out.n = AsVec3(n, "n");
  if (out.n == Vec3(0.0)) throw Error(ErrorCode::kDegenerateInput, "Region: n is the zero vector");
  std::size_t k = 0;
  for (nb::handle loop : loops) {
    const std::string name = "loop " + std::to_string(k);
    nb::object a = AsFloat64(loop, "Region: " + name, true);
    const Rows rows = nb::cast<Rows>(a);
    const RowView view(rows, name.c_str());
    view.CheckFinite("Region");
    std::vector<Vec3> p(view.rows());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = view[i];
    out.region.loops.push_back(hs::LoopFromPoints(p));
    ++k;
  }
  if (check) out.RequireValid("Region");
  return out;
}

void RequireSameFrame(const char* function, const PyRegion& a, const PyRegion& b) {
  if (a.x != b.x || a.n != b.n) {
    throw Error(ErrorCode::kPrecondition,
                std::string(function) + ": the regions have different centres or normals (x " +
                    FormatVec(a.x) + " and " + FormatVec(b.x) + ", n " + FormatVec(a.n) + " and " +
                    FormatVec(b.n) + ")");
  }
}

PyRegion Apply(const char* function, PyRegion& a, PyRegion& b, hs::BooleanOp op) {
  RequireSameFrame(function, a, b);
  a.RequireValid(function);
  b.RequireValid(function);
  PyRegion out;
  out.x = a.x;
  out.n = a.n;
  out.checked = true;  // boolean.h: outputs are valid regions
  {
    nb::gil_scoped_release release;
    out.region = hs::Boolean(a.x, a.region, b.region, op);
  }
  return out;
}

nb::ndarray<nb::numpy, double> LoopArray(const Vec3& x, const hs::Loop& loop) {
  const std::vector<Vec3> d = loop.Directions(x);
  nb::ndarray<nb::numpy, double> out = NewArray<double>(d.size(), 3);
  double* p = out.data();
  for (std::size_t i = 0; i < d.size(); ++i) {
    p[3 * i] = d[i].x;
    p[3 * i + 1] = d[i].y;
    p[3 * i + 2] = d[i].z;
  }
  return out;
}

const char* LocateName(hs::PointInRegion where) {
  switch (where) {
    case hs::PointInRegion::kOutside:
      return "outside";
    case hs::PointInRegion::kInside:
      return "inside";
    case hs::PointInRegion::kBoundary:
      return "boundary";
  }
  return "outside";
}

}  // namespace

void RegisterRegion(nb::module_& m) {
  nb::class_<PyRegion>(
      m, "Region",
      "A region on the sphere of directions seen from a centre x, inside the closed hemisphere "
      "of a normal n (hemisphere/boolean.h): a set of loops, each a cyclic list of explicit "
      "points p (direction p - x) joined by great-circle edges. The region lies to the LEFT of "
      "every edge walking on the sphere seen from outside: outer boundaries counter-clockwise "
      "seen from outside (clockwise seen from x), holes clockwise. Every decision of the "
      "operations is an exact predicate; only areas are rounded.")
      .def(
          "__init__",
          [](PyRegion* self, nb::handle loops, nb::handle x, nb::handle n, bool check) {
            new (self) PyRegion(MakeRegion(loops, x, n, check));
          },
          "loops"_a, "x"_a = nb::make_tuple(0.0, 0.0, 0.0), "n"_a = nb::make_tuple(0.0, 0.0, 1.0),
          "check"_a = true,
          "Region(loops, x=(0, 0, 0), n=(0, 0, 1), check=True).\n\n"
          "loops: a sequence of (k, 3) arrays of points, one per loop (edge i from point i to "
          "point i + 1, the last back to the first). x: the centre. n: the normal of a "
          "hemisphere holding the region (the precondition of every operation).\n"
          "With check (default) the region is checked exactly (boolean.h IsValid, every vertex "
          "in the closed hemisphere of n) and an invalid one raises InputError with the reason "
          "(fewer than 3 vertices, a degenerate edge, crossing or overlapping edges, a "
          "T-junction, a spike, a vertex below the horizon). check=False defers the check to "
          "the first operation or measurement. Non-finite coordinates raise InputError naming "
          "the loop and vertex row; wrong shapes raise InputError.")
      .def_static(
          "hemisphere",
          [](nb::handle x, nb::handle n) {
            PyRegion out;
            out.x = AsVec3(x, "x");
            out.n = AsVec3(n, "n");
            out.region = hs::HemisphereRegion(out.n);
            out.checked = true;
            return out;
          },
          "x"_a = nb::make_tuple(0.0, 0.0, 0.0), "n"_a = nb::make_tuple(0.0, 0.0, 1.0),
          "The closed hemisphere {d : n . d >= 0} seen from x as a region (one loop of four "
          "implicit vertices on the horizon). n = 0 raises InputError.")
      .def_prop_ro(
          "x", [](const PyRegion& r) { return nb::make_tuple(r.x.x, r.x.y, r.x.z); },
          "The centre x the region is seen from.")
      .def_prop_ro(
          "n", [](const PyRegion& r) { return nb::make_tuple(r.n.x, r.n.y, r.n.z); },
          "The normal of the hemisphere the region lies in.")
      .def(
          "intersection",
          [](PyRegion& a, PyRegion& b) {
            return Apply("intersection", a, b, hs::BooleanOp::kIntersection);
          },
          "other"_a,
          "The regularised intersection (closure of the interior of the set intersection): "
          "zero-area parts are dropped (a shared edge or a point contact gives nothing). Both "
          "regions must have the same x and n (else InputError).")
      .def(
          "difference",
          [](PyRegion& a, PyRegion& b) {
            return Apply("difference", a, b, hs::BooleanOp::kDifference);
          },
          "other"_a, "self minus other, regularised: never a dangling edge or a zero-width sliver.")
      .def(
          "union",
          [](PyRegion& a, PyRegion& b) { return Apply("union", a, b, hs::BooleanOp::kUnion); },
          "other"_a,
          "The regularised union: shapes with exactly shared sides are merged across them.")
      .def("__and__",
           [](PyRegion& a, PyRegion& b) {
             return Apply("intersection", a, b, hs::BooleanOp::kIntersection);
           })
      .def("__or__",
           [](PyRegion& a, PyRegion& b) { return Apply("union", a, b, hs::BooleanOp::kUnion); })
      .def("__sub__",
           [](PyRegion& a, PyRegion& b) {
             return Apply("difference", a, b, hs::BooleanOp::kDifference);
           })
      .def(
          "area",
          [](PyRegion& r) {
            r.RequireValid("area");
            return hs::SolidAngle(r.x, r.region, r.n);
          },
          "The solid angle in steradians (holes count negative), a rounded measurement with "
          "form_factor.h's accuracy per loop; 0 for the empty region.")
      .def(
          "form_factor",
          [](PyRegion& r) {
            r.RequireValid("form_factor");
            return hs::Measure(r.x, r.region, r.n).form_factor;
          },
          "The form factor from a differential area at x with normal n (paper eq. 3, "
          "dimensionless, 1 for the whole hemisphere); rounded like area().")
      .def(
          "topology",
          [](PyRegion& r) {
            r.RequireValid("topology");
            const hs::RegionTopology t = hs::Topology(r.x, r.region, r.n);
            return std::make_pair(t.pieces, t.holes);
          },
          "(pieces, holes): counts of outer boundaries and holes, decided exactly.")
      .def(
          "locate",
          [](PyRegion& r, nb::handle q) {
            r.RequireValid("locate");
            const Vec3 p = AsVec3(q, "q");
            return LocateName(hs::Locate(r.x, r.region, hs::SphericalVertex::Explicit(p)));
          },
          "q"_a,
          "Where the point q (direction q - x) lies: 'inside', 'outside' or 'boundary' (exact).")
      .def(
          "is_valid", [](const PyRegion& r) { return hs::IsValid(r.x, r.region, nullptr, &r.n); },
          "True when the region is valid (boolean.h): loops of 3 or more vertices, "
          "non-degenerate edges shorter than pi, no crossing or overlapping edges, no "
          "T-junctions, no spikes, every vertex in the closed hemisphere of n. Exact.")
      .def(
          "invalid_reason",
          [](const PyRegion& r) -> std::optional<std::string> {
            std::string why;
            if (hs::IsValid(r.x, r.region, &why, &r.n)) return std::nullopt;
            return why;
          },
          "None for a valid region, else why it is not valid (IsValid's reason).")
      .def(
          "loops",
          [](const PyRegion& r) {
            std::vector<nb::ndarray<nb::numpy, double>> out;
            for (const hs::Loop& loop : r.region.loops) out.push_back(LoopArray(r.x, loop));
            return out;
          },
          "The loops as a list of (k, 3) float64 arrays of vertex DIRECTIONS from x (explicit "
          "vertices: p - x rounded; implicit ones: robust::ImplicitDirection), for measurement "
          "and display; the region's decisions use the exact vertices, not these.")
      .def(
          "__iter__",
          [](const PyRegion& r) {
            nb::list out;
            for (const hs::Loop& loop : r.region.loops) out.append(LoopArray(r.x, loop));
            return nb::iter(out);
          },
          "Iterates over loops() (the loops' vertex directions from x).")
      .def(
          "__len__", [](const PyRegion& r) { return r.region.loops.size(); },
          "The number of loops.")
      .def_prop_ro(
          "vertex_count", [](const PyRegion& r) { return r.region.vertex_count(); },
          "The number of vertices over all loops.")
      .def(
          "empty", [](const PyRegion& r) { return r.region.empty(); },
          "True for the empty region (no loops).")
      .def("__repr__", [](const PyRegion& r) {
        return "Region(" + std::to_string(r.region.loops.size()) + " loops, " +
               std::to_string(r.region.vertex_count()) + " vertices, x=" + FormatVec(r.x) +
               ", n=" + FormatVec(r.n) + ")";
      });
}

}  // namespace nusselt::python

// python/src/predicates.cc — the robust/ predicates over arrays of rows.
//
// Each function evaluates the exact C++ predicate row by row with the GIL released and returns
// the signs as int8 (-1, 0, 1). Which stage decided a row never changes its sign
// (robust/predicates.h). The contracts (meaning, orientation, when zero) are in the docstrings of
// nusselt/__init__.py, which is what users call.
//
// Non-finite input: the predicates themselves reject a NaN or an infinity by throwing
// kNonFiniteInput (never a wrong sign), so the loop has no finiteness pass of its own; when a
// row throws, the arguments of that row are searched for the culprit and the error is raised
// again naming the argument and its row. Every other error (compare_along_arc's precondition) is
// raised again with the row prepended. Rows before the failing one are not reported.
#include <type_traits>
#include <vector>

#include "bind.h"

namespace nusselt::python {
namespace {

using robust::GreatCircle;
using robust::Sign;
using Signs = nb::ndarray<nb::numpy, std::int8_t>;

// A great-circle argument: an edge (points p, q) or a plane (normal p; q unused).
struct CircleView {
  RowView p, q;
  bool plane;
  template <bool kUnit>
  GreatCircle At(std::size_t i) const {
    return plane ? GreatCircle::Plane(p.At<kUnit>(i))
                 : GreatCircle::Edge(p.At<kUnit>(i), q.At<kUnit>(i));
  }
};

// out[i] = sign(i, unit) for every broadcast row i of `args`, with the GIL released; errors as in
// the file comment. `unit` is std::true_type when every argument has unit column stride (then
// RowView::At<true> reads it), std::false_type otherwise: one loop per case, so the common
// C-ordered input gets the loop with constant strides.
template <class SignOfRow>
Signs Run(const char* function, const std::vector<const RowView*>& args, SignOfRow sign) {
  const std::size_t n = BroadcastRows(function, args);
  Signs out = NewArray<std::int8_t>(n);
  std::int8_t* s = out.data();
  bool unit = true;
  for (const RowView* a : args) unit = unit && a->unit_columns();
  nb::gil_scoped_release release;
  std::size_t i = 0;
  try {
    if (unit) {
      for (; i < n; ++i) s[i] = static_cast<std::int8_t>(robust::ToInt(sign(i, std::true_type{})));
    } else {
      for (; i < n; ++i) s[i] = static_cast<std::int8_t>(robust::ToInt(sign(i, std::false_type{})));
    }
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kNonFiniteInput) {
      for (const RowView* a : args) a->CheckFiniteRow(function, i);
    }
    throw Error(e.code(),
                std::string(function) + ": row " + std::to_string(i) + ": " + MessageBody(e));
  }
  return out;
}

Signs Orient(const Rows& x, const Rows& a, const Rows& b, const Rows& c) {
  const RowView vx(x, "x"), va(a, "a"), vb(b, "b"), vc(c, "c");
  return Run("orient", {&vx, &va, &vb, &vc}, [&](std::size_t i, auto u) {
    constexpr bool k = decltype(u)::value;
    return robust::Orient(vx.At<k>(i), va.At<k>(i), vb.At<k>(i), vc.At<k>(i));
  });
}

Signs PlaneSide(const Rows& x, const Rows& nrm, const Rows& v) {
  const RowView vx(x, "x"), vn(nrm, "n"), vv(v, "v");
  return Run("plane_side", {&vx, &vn, &vv}, [&](std::size_t i, auto u) {
    constexpr bool k = decltype(u)::value;
    return robust::PlaneSide(vx.At<k>(i), vn.At<k>(i), vv.At<k>(i));
  });
}

Signs ImplicitSide(const Rows& x, const Rows& p1, const Rows& q1, bool plane1, const Rows& p2,
                   const Rows& q2, bool plane2, const Rows& p3, const Rows& q3, bool plane3) {
  const RowView vx(x, "x");
  const CircleView c1{RowView(p1, plane1 ? "c1.n" : "c1.a"), RowView(q1, "c1.b"), plane1};
  const CircleView c2{RowView(p2, plane2 ? "c2.n" : "c2.a"), RowView(q2, "c2.b"), plane2};
  const CircleView c3{RowView(p3, plane3 ? "c3.n" : "c3.a"), RowView(q3, "c3.b"), plane3};
  std::vector<const RowView*> used = {&vx, &c1.p, &c2.p, &c3.p};
  if (!plane1) used.push_back(&c1.q);
  if (!plane2) used.push_back(&c2.q);
  if (!plane3) used.push_back(&c3.q);
  return Run("implicit_side", used, [&](std::size_t i, auto u) {
    constexpr bool k = decltype(u)::value;
    return robust::ImplicitSide(vx.At<k>(i), c1.At<k>(i), c2.At<k>(i), c3.At<k>(i));
  });
}

Signs CompareAlongArc(const Rows& x, const Rows& a, const Rows& b, const Rows& p1, const Rows& q1,
                      bool plane1, const Rows& p2, const Rows& q2, bool plane2) {
  const RowView vx(x, "x"), va(a, "a"), vb(b, "b");
  const CircleView d1{RowView(p1, plane1 ? "d1.n" : "d1.a"), RowView(q1, "d1.b"), plane1};
  const CircleView d2{RowView(p2, plane2 ? "d2.n" : "d2.a"), RowView(q2, "d2.b"), plane2};
  std::vector<const RowView*> used = {&vx, &va, &vb, &d1.p, &d2.p};
  if (!plane1) used.push_back(&d1.q);
  if (!plane2) used.push_back(&d2.q);
  return Run("compare_along_arc", used, [&](std::size_t i, auto u) {
    constexpr bool k = decltype(u)::value;
    return robust::CompareAlongArc(vx.At<k>(i), va.At<k>(i), vb.At<k>(i), d1.At<k>(i), d2.At<k>(i));
  });
}

}  // namespace

void RegisterPredicates(nb::module_& m) {
  m.def("orient", &Orient, nb::arg("x"), nb::arg("a"), nb::arg("b"), nb::arg("c"),
        "Signs of Orient(x, a, b, c) = sign det(a - x, b - x, c - x) per row (int8). Arguments: "
        "float64 arrays of shape (M, 3), M = 1 or N. See nusselt.orient.");
  m.def("plane_side", &PlaneSide, nb::arg("x"), nb::arg("n"), nb::arg("v"),
        "Signs of PlaneSide(x, n, v) = sign(n . (v - x)) per row (int8). See nusselt.plane_side.");
  m.def("implicit_side", &ImplicitSide, nb::arg("x"), nb::arg("p1"), nb::arg("q1"),
        nb::arg("plane1"), nb::arg("p2"), nb::arg("q2"), nb::arg("plane2"), nb::arg("p3"),
        nb::arg("q3"), nb::arg("plane3"),
        "Signs of ImplicitSide(x, c1, c2, c3) = sign det(n1, n2, n3) per row (int8); circle i is "
        "Edge(p_i, q_i), or Plane(p_i) when plane_i (q_i unused). See nusselt.implicit_side.");
  m.def("compare_along_arc", &CompareAlongArc, nb::arg("x"), nb::arg("a"), nb::arg("b"),
        nb::arg("p1"), nb::arg("q1"), nb::arg("plane1"), nb::arg("p2"), nb::arg("q2"),
        nb::arg("plane2"),
        "Signs of CompareAlongArc(x, a, b, d1, d2) per row (int8); circles as in implicit_side. "
        "See nusselt.compare_along_arc.");
}

}  // namespace nusselt::python

// Python bindings of pinneck's compiled core (module pinneck._core), with nanobind. The
// integration loop runs with the GIL released, so that threads run runs in parallel.
#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <limits>
#include <memory>
#include <string>

#include "bdf.hpp"
#include "csv.hpp"
#include "hic.hpp"
#include "cvbdf.hpp"
#include "linear_ode.hpp"
#include "neck_core.hpp"

namespace nb = nanobind;
using namespace nb::literals;
using pinneck::IVec;
using pinneck::Mat;
using pinneck::Vec;

namespace {

pinneck::Poly make_poly(const Vec& x, const Mat& c) {
  pinneck::Poly p;
  p.x.assign(x.data(), x.data() + x.size());
  p.c = c;
  if (p.c.rows() < 1 || static_cast<Eigen::Index>(p.x.size()) != p.c.rows() + 1)
    throw std::invalid_argument("a polynomial needs m + 1 breakpoints for m pieces");
  return p;
}

// The attributes every integrator shows, and its solution at the output times reached.
template <class It, class Class>
void bind_results(Class& cls) {
  cls.def("advance", &It::advance, "t_stop"_a,
          "max_steps"_a = std::numeric_limits<long>::max(),
          nb::call_guard<nb::gil_scoped_release>())
      .def_ro("status", &It::status)
      .def_ro("message", &It::message)
      .def_ro("nfev", &It::nfev)
      .def_ro("njev", &It::njev)
      .def_ro("nlu", &It::nlu)
      .def_ro("steps", &It::steps)
      .def_ro("t", &It::t)
      .def_ro("t_event", &It::t_event)
      .def_ro("y_event", &It::y_event)
      .def("solution", [](const It& it) {
        const Eigen::Index k = static_cast<Eigen::Index>(it.ts.size());
        Vec t(k);
        Mat y(it.ys.empty() ? 0 : it.ys[0].size(), k);
        for (Eigen::Index i = 0; i < k; ++i) {
          t[i] = it.ts[i];
          y.col(i) = it.ys[i];
        }
        return std::make_tuple(t, y);
      });
}

// The CVODE-style loop (cvbdf.hpp) on a system: atol one value per component or one for all.
template <class System>
void bind_cvbdf(nb::module_& m, const char* name) {
  using It = pinneck::Cvbdf<System>;
  nb::class_<It> cls(m, name);
  cls.def(nb::init<System&, double, const Vec&, double, double, const Vec&, double,
                   const Vec&>(),
          "system"_a, "t0"_a, "y0"_a, "t_bound"_a, "rtol"_a, "atol"_a, "max_step"_a,
          "t_eval"_a, nb::keep_alive<1, 2>(), nb::call_guard<nb::gil_scoped_release>())
      .def_ro("error_test_failures", &It::error_test_failures)
      .def_ro("convergence_failures", &It::convergence_failures)
      .def_ro("newton_iterations", &It::newton_iterations);
  bind_results<It>(cls);
}

using ScipyBdf = pinneck::Bdf<pinneck::NeckCore>;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "pinneck's compiled core (C++17 on Pinocchio's C++ API): see pinneck.physics.core";
  m.attr("PINOCCHIO_VERSION") = PINNECK_PINOCCHIO_VERSION;
  // advance(t_stop, max_steps): the step bound (pinneck.physics.core.solve checks for it).
  m.attr("ADVANCE_MAX_STEPS") = true;
  m.def("format_rows", [](const Eigen::Ref<const RowMat>& values, int precision) {
    std::string text;
    {
      nb::gil_scoped_release release;
      text = pinneck::format_rows(values.data(), values.rows(), values.cols(),
                                  values.outerStride(), 1, precision);
    }
    return nb::bytes(text.data(), text.size());
  }, "values"_a, "precision"_a, "CSV rows of the values as printf's %.<precision>g (bytes).");
  m.def("hic_candidates", [](const Vec& t, const Vec& v, double limit, double tie,
                             double margin) {
    if (t.size() != v.size()) throw std::invalid_argument("hic_candidates: t and v differ");
    pinneck::HicCandidates c;
    {
      nb::gil_scoped_release release;
      c = pinneck::hic_candidates(t.data(), v.data(), t.size(), limit, tie, margin);
    }
    return std::make_tuple(c.lag, c.start, c.flat_lag, c.flat_start, c.lags);
  }, "t"_a, "v"_a, "limit"_a, "tie"_a, "margin"_a,
        "HIC's candidate windows: (lag, start, flat lag, its first start, lags with a window).");

  nb::class_<pinneck::Profile>(m, "Profile")
      .def_static("zero", []() { return pinneck::Profile(); })
      .def_static("half_sine", [](double peak, double duration, double start) {
        pinneck::Profile p;
        p.kind = 1;
        p.peak = peak;
        p.duration = duration;
        p.start = start;
        return p;
      })
      .def_static("spline", [](const Vec& x, const Mat& ca, const Mat& cv, const Mat& cx,
                               double t0, double t1, double v1, double x1) {
        pinneck::Profile p;
        p.kind = 2;
        p.a = make_poly(x, ca);
        p.v = make_poly(x, cv);
        p.x = make_poly(x, cx);
        p.t0 = t0;
        p.t1 = t1;
        p.v1 = v1;
        p.x1 = x1;
        return p;
      });

  nb::class_<pinneck::Angle>(m, "Angle")
      .def_static("none", []() { return pinneck::Angle(); })
      .def_static("spline", [](const Vec& x, const Mat& c0, const Mat& c1, const Mat& c2,
                               double lo, double hi) {
        pinneck::Angle a;
        a.none = false;
        a.f = make_poly(x, c0);
        a.d1 = make_poly(x, c1);
        a.d2 = make_poly(x, c2);
        a.lo = lo;
        a.hi = hi;
        return a;
      })
      .def_rw("offset", &pinneck::Angle::offset);

  nb::class_<pinneck::Motion>(m, "Motion")
      .def("__init__", [](pinneck::Motion* self, const pinneck::Profile& tx,
                          const pinneck::Profile& ty, const pinneck::Profile& tz,
                          const pinneck::Angle& rot, const Eigen::Vector3d& axis,
                          const Eigen::Vector3d& point) {
        new (self) pinneck::Motion();
        self->tx = tx;
        self->ty = ty;
        self->tz = tz;
        self->rot = rot;
        for (int k = 0; k < 3; ++k) {
          self->axis[k] = axis[k];
          self->point[k] = point[k];
        }
      })
      .def("state", [](pinneck::Motion& self, double t) {
        Vec out(19);
        self.state(t, out.data());
        return out;
      });

  nb::class_<pinneck::Tree>(m, "Tree")
      .def("__init__", [](pinneck::Tree* self, const IVec& counts, const IVec& types,
                          const IVec& parents, const Mat& placements, const Mat& inertias) {
        new (self) pinneck::Tree{counts, types, parents, placements, inertias};
      });

  nb::class_<pinneck::NeckCore>(m, "Core")
      .def("__init__",
           [](pinneck::NeckCore* self, const pinneck::Tree& tree, const pinneck::Tree& chain,
              const Vec& gravity, const Mat& stop,
              const Vec& band, int unloading, bool muscles, double kp, double kd,
              double max_moment, const IVec& muscle_axes, const Mat& r0t, int head_joint,
              const IVec& off, const Vec& limits, const Vec& q0, const Vec& act_t,
              const Vec& act_a, double tone, const IVec& visco_index, const Vec& visco_g,
              const Vec& visco_tau, const pinneck::Motion& motion) {
             if (act_t.size() != act_a.size() || act_t.size() == 1)
               throw std::invalid_argument(
                   "the activation table needs as many times as values, none or at least 2");
             for (Eigen::Index k = 1; k < act_t.size(); ++k)
               if (!(act_t[k] > act_t[k - 1]))
                 throw std::invalid_argument("the activation table's times must increase");
             if (stop.rows() != 8)
               throw std::invalid_argument(
                   "the stop table needs 8 rows (k0, k1, c0, c1, xmin, xmax, preload, c1b)");
             const Eigen::Index nv = gravity.size() > 0 ? q0.size() : 0;
             if (visco_g.size() != visco_index.size() || visco_tau.size() != visco_index.size())
               throw std::invalid_argument(
                   "the viscoelastic arms need one g1 and one tau1 per coordinate index");
             for (Eigen::Index k = 0; k < visco_index.size(); ++k) {
               if (visco_index[k] < 0 || visco_index[k] >= nv)
                 throw std::invalid_argument("a viscoelastic arm's coordinate index is out of range");
               if (!(visco_g[k] > 0.0) || !(visco_tau[k] > 0.0))
                 throw std::invalid_argument("a viscoelastic arm needs g1 > 0 and tau1 > 0");
             }
             pinneck::Spec s;
             s.tree = tree;
             s.chain = chain;
             s.gravity = gravity;
             s.stop = stop;
             s.band = band;
             s.unloading = unloading;
             s.muscles = muscles;
             s.kp = kp;
             s.kd = kd;
             s.max_moment = max_moment;
             s.muscle_axes = muscle_axes;
             s.r0t = r0t;
             s.head_joint = head_joint;
             s.off = off;
             s.limits = limits;
             s.q0 = q0;
             s.act_t = act_t;
             s.act_a = act_a;
             s.tone = tone;
             s.visco_index = visco_index;
             s.visco_g = visco_g;
             s.visco_tau = visco_tau;
             new (self) pinneck::NeckCore(s, motion);
           })
      .def_prop_ro("n", &pinneck::NeckCore::n)
      .def_prop_ro("m", &pinneck::NeckCore::m)
      .def("rhs", [](pinneck::NeckCore& c, double t, const Vec& y) {
        Vec f;
        c.rhs(t, y, f);
        return f;
      }, nb::call_guard<nb::gil_scoped_release>())
      .def("jacobian", &pinneck::NeckCore::jacobian, nb::call_guard<nb::gil_scoped_release>())
      .def("tissue_forces", [](pinneck::NeckCore& c, const Vec& y) {
        Vec tau;
        c.tissue_forces(y, tau);
        return tau;
      })
      .def("muscle_forces", [](pinneck::NeckCore& c, double t, const Vec& y) {
        Vec tau;
        c.muscle_forces(t, y, tau);
        return tau;
      })
      .def("accelerations", [](pinneck::NeckCore& c, const Vec& t, const Mat& y) {
        Mat out(c.n(), t.size());
        for (Eigen::Index k = 0; k < t.size(); ++k) {
          Vec a(c.n());
          c.accelerations(t[k], y.col(k), a);
          out.col(k) = a;
        }
        return out;
      }, nb::call_guard<nb::gil_scoped_release>())
      .def("newton_solve", [](pinneck::NeckCore& c, double t, const Vec& y, double cc,
                              const Vec& b) {
        c.newton_data(t, y);
        c.factor(cc);
        Vec x;
        c.solve(b, x);
        return x;
      })
      .def("activation", &pinneck::NeckCore::activation, "t"_a)
      .def("event", &pinneck::NeckCore::event)
      .def("channels", &pinneck::NeckCore::channels, "t"_a, "y"_a, "frame_joints"_a,
           "frame_placements"_a, "rel_a"_a, "rel_b"_a, "load_joints"_a, "light"_a = IVec(),
           "light_frames"_a = IVec(), nb::call_guard<nb::gil_scoped_release>())
      .def("timings", [](pinneck::NeckCore& c, double t, const Vec& y, int reps) {
        double rhs_us = 0.0, aba_us = 0.0;
        c.timings(t, y, reps, rhs_us, aba_us);
        return std::make_tuple(rhs_us, aba_us);
      }, nb::call_guard<nb::gil_scoped_release>())
      .def("torso", [](pinneck::NeckCore& c, double t) {
        Vec out(19);
        c.torso(t, out.data());
        return out;
      });

  // scipy's BDF, step for step (bdf.hpp): the baseline of the tests and benchmarks
  nb::class_<ScipyBdf> scipy_bdf(m, "ScipyBdf");
  scipy_bdf.def(nb::init<pinneck::NeckCore&, double, const Vec&, double, double, double, double,
                         const Vec&>(),
                "core"_a, "t0"_a, "y0"_a, "t_bound"_a, "rtol"_a, "atol"_a, "max_step"_a,
                "t_eval"_a, nb::keep_alive<1, 2>(), nb::call_guard<nb::gil_scoped_release>());
  bind_results<ScipyBdf>(scipy_bdf);
  bind_cvbdf<pinneck::NeckCore>(m, "Integrator");

  nb::class_<pinneck::LinearOde>(m, "LinearOde")
      .def("__init__", [](pinneck::LinearOde* self, const Mat& a, double limit) {
        new (self) pinneck::LinearOde();
        self->a = a;
        self->limit = limit;
      }, "a"_a, "limit"_a = std::numeric_limits<double>::infinity())
      .def("rhs", [](pinneck::LinearOde& s, double t, const Vec& y) {
        Vec f;
        s.rhs(t, y, f);
        return f;
      });
  bind_cvbdf<pinneck::LinearOde>(m, "LinearIntegrator");
}

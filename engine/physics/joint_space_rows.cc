#include "engine/physics/joint_space_rows.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tb {

void PlaneSpace(const Eigen::Vector3d& n, Eigen::Vector3d* p, Eigen::Vector3d* q) {
  if (std::fabs(n.z()) > 0.70710678118654752440) {
    const double a = n.y() * n.y() + n.z() * n.z(), k = 1.0 / std::sqrt(a);
    *p = Eigen::Vector3d(0, -n.z() * k, n.y() * k);
    *q = Eigen::Vector3d(a * k, -n.x() * p->z(), n.x() * p->y());
  } else {
    const double a = n.x() * n.x() + n.y() * n.y(), k = 1.0 / std::sqrt(a);
    *p = Eigen::Vector3d(-n.y() * k, n.x() * k, 0);
    *q = Eigen::Vector3d(-n.z() * p->y(), n.z() * p->x(), a * k);
  }
}

bool AddContactRows(JointSpaceDynamics& js, JointSpaceContact& c, double h, double surface_layer, double friction_cfm) {
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d& vb = c.velocity_b;
  Eigen::Vector3d rel = (c.body_a >= 0 ? js.pointVelocity(c.body_a, c.position) : Eigen::Vector3d::Zero()) - vb;
  if (c.body_b >= 0) rel -= js.pointVelocity(c.body_b, c.position);
  const Eigen::Vector3d& n = c.normal;
  double cn = c.soft_erp / h * std::max(0.0, c.depth - surface_layer);
  if (c.bounce > 0.0) {
    const double outgoing = n.dot(rel);
    if (outgoing < -c.bounce_vel) cn = std::max(cn, -c.bounce * outgoing);
  }
  const int rn = js.addRow(cn + n.dot(vb), 0.0, inf, c.soft_cfm, -1, c.key);
  if (rn < 0) return false;
  c.row = rn;
  if (c.body_a >= 0) js.addPointRow(c.body_a, c.position, n, 1.0, js.rowData(rn));
  if (c.body_b >= 0) js.addPointRow(c.body_b, c.position, n, -1.0, js.rowData(rn));
  if (!(c.mu > 0.0)) return true;
  PlaneSpace(n, &c.tangent[0], &c.tangent[1]);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& u = c.tangent[k];
    const int rt = js.addRow(u.dot(vb), -c.mu, c.mu, friction_cfm, rn, c.key ? c.key | uint64_t(k + 1) : 0);
    if (rt < 0) return false;
    if (c.body_a >= 0) js.addPointRow(c.body_a, c.position, u, 1.0, js.rowData(rt));
    if (c.body_b >= 0) js.addPointRow(c.body_b, c.position, u, -1.0, js.rowData(rt));
  }
  return true;
}

bool AddLimitRow(JointSpaceDynamics& js, const JointSpaceLimit& l, double h, double erp, double cfm) {
  const double inf = std::numeric_limits<double>::infinity();
  const bool at_stop = l.lower <= l.upper && (l.q <= l.lower || l.q >= l.upper);
  const double fmax = l.friction > 0.0 ? l.friction : 0.0;
  if (!at_stop && !(fmax > 0.0)) return true;
  double c = 0.0, lo = -fmax, hi = fmax;
  if (at_stop) {
    // ODE's stop row (world ERP and CFM, from the position at the step's
    // start); under friction, the row may also pull towards the stop by fmax
    const bool low = l.q <= l.lower;
    c = -erp / h * (l.q - (low ? l.lower : l.upper));
    lo = l.lower == l.upper ? -inf : low ? -fmax : -inf;
    hi = l.lower == l.upper ? inf : low ? inf : fmax;
  }
  const int row = js.addRow(c, lo, hi, cfm, -1, l.key);
  if (row < 0) return false;
  js.rowData(row)[l.body] = 1.0;
  return true;
}

Eigen::Vector3d ContactForce(const JointSpaceDynamics& js, const JointSpaceContact& c) {
  const Eigen::VectorXd& lambda = js.lambda();
  Eigen::Vector3d f = lambda[c.row] * c.normal;
  if (c.mu > 0.0) f += lambda[c.row + 1] * c.tangent[0] + lambda[c.row + 2] * c.tangent[1];
  return f;
}

}  // namespace tb

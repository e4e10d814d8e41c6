/**
 * Pieces of random URDF text for the importer's tests, each drawing from `r` in the order it
 * is called: a vector of three numbers in a range (4 decimals), and an <inertial> whose
 * principal moments satisfy the triangle inequality (rotated by a random rpy).
 */
export function urdfPieces(r: () => number) {
  const num = (lo: number, hi: number) => (lo + (hi - lo) * r()).toFixed(4);
  const vec = (lo: number, hi: number) => `${num(lo, hi)} ${num(lo, hi)} ${num(lo, hi)}`;
  const inertial = () => {
    const a = 0.02 + 0.05 * r();
    const b = 0.02 + 0.05 * r();
    const c = Math.abs(a - b) + 0.01 + 0.03 * r();
    return `<inertial><origin xyz="${vec(-0.1, 0.1)}" rpy="${vec(-1, 1)}"/><mass value="${num(0.5, 3)}"/><inertia ixx="${a.toFixed(4)}" iyy="${b.toFixed(4)}" izz="${c.toFixed(4)}" ixy="0.001" ixz="-0.002" iyz="0.0005"/></inertial>`;
  };
  return { vec, inertial };
}

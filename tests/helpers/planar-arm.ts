/**
 * A planar arm of n revolute joints with parallel axes, every length, mass and inertia a
 * symbol (the chain of parallel axes): standard DH, twists 0, gravity in the plane.
 */
export function planarArm(n: number): Record<string, unknown> {
  const values: Record<string, number> = { g: 9.81 };
  const links = Array.from({ length: n }, (_, k) => {
    const i = k + 1;
    Object.assign(values, { [`l${i}`]: 0.3, [`m${i}`]: 1 + 0.1 * i, [`r${i}`]: 0.15 });
    Object.assign(values, { [`Izz${i}`]: 0.01 * i });
    return {
      type: 'R',
      a: `l${i}`,
      mass: `m${i}`,
      com: [`-r${i}`, 0, 0],
      inertia: { zz: `Izz${i}` },
    };
  });
  return {
    name: `planar ${n}R arm, symbolic`,
    convention: 'standard',
    gravity: [0, '-g', 0],
    links,
    values,
  };
}

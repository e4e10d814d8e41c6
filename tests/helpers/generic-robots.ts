/**
 * Serial arms with generic geometry (twists and offsets that are not quarter turns), the
 * robots whose expanded closed form grows beyond any budget: every twist and offset a
 * decimal (measured) number or a symbol, lengths and inertial parameters symbols.
 */
export function genericArm(n: number, twists: 'decimal' | 'symbolic'): Record<string, unknown> {
  const values: Record<string, number> = { g: 9.81 };
  const alphas = [0.3, -1.2, 0.7, 1.9, -0.45, 1.1, -0.8, 0.25];
  const offsets = [0.11, -0.23, 0.37, -0.05, 0.19, -0.31, 0.07, 0.13];
  const links = Array.from({ length: n }, (_, k) => {
    const i = k + 1;
    const sym = (name: string, x: number) => {
      values[name] = x;
      return name;
    };
    return {
      type: 'R',
      theta: twists === 'decimal' ? String(offsets[k]) : sym(`th${i}`, offsets[k]!),
      d: sym(`d${i}`, 0.1 + 0.02 * i),
      a: sym(`a${i}`, 0.2 - 0.01 * i),
      alpha: twists === 'decimal' ? String(alphas[k]) : sym(`alpha${i}`, alphas[k]!),
      mass: sym(`m${i}`, 2 + 0.3 * i),
      com: [sym(`rx${i}`, 0.01 * i), sym(`ry${i}`, -0.02), sym(`rz${i}`, 0.05)],
      inertia: {
        xx: sym(`Ixx${i}`, 0.05),
        yy: sym(`Iyy${i}`, 0.06),
        zz: sym(`Izz${i}`, 0.04),
        xy: sym(`Ixy${i}`, 0.001),
        xz: sym(`Ixz${i}`, -0.002),
        yz: sym(`Iyz${i}`, 0.0015),
      },
      Ia: sym(`Ia${i}`, 0.01),
    };
  });
  return {
    name: `${n}R arm, generic ${twists} twists, symbolic inertials`,
    convention: 'standard',
    inertiaFrame: 'com',
    gravity: ['0', '0', '-g'],
    links,
    values,
  };
}

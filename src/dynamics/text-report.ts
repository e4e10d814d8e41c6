/** The derivation as plain text: what `dynagen derive` prints and the page's "Copy text". */
import {
  conventionText,
  type DerivationReport,
  type DroppedTerms,
  type SignificanceReport,
} from './report';
import { floatingText } from './floating-print';

const g3 = (x: number) => Number(x.toPrecision(3)).toString();

/** `   # 12 terms dropped, |error| <= 3.1e-6` after an entry that lost terms. */
export function droppedNote(x: DroppedTerms | undefined): string {
  if (!x || (x.dropped === 0 && x.bound === 0)) return '';
  const what = x.dropped === 0 ? 'rounded' : `${x.dropped} term${x.dropped > 1 ? 's' : ''} dropped`;
  return `   # ${what}, |error| <= ${g3(x.bound)}`;
}

/** The note after c_ijk: none for a name that repeats an entry (c211 = -c112), which has it. */
export function christoffelNote(
  sig: SignificanceReport | undefined,
  i: number,
  j: number,
  k: number,
): string {
  return sig?.christoffelSame[i]![j]![k] ? '' : droppedNote(sig?.christoffel[i]![j]![k]);
}

/** `   # |error| <= R*|qd|_1` after an entry of C printed from filtered Christoffel symbols. */
export function coriolisNote(x: { rate: number } | undefined): string {
  if (!x || x.rate === 0) return '';
  return `   # |error| <= ${g3(x.rate)}*|qd|_1`;
}

/** `   # |error| <= G + A*|qdd|_1 + R*|qd|_1^2` after a torque printed from filtered entries. */
export function torqueNote(
  x: { gravity: number; accel: number; rate: number } | undefined,
): string {
  if (!x || x.gravity + x.accel + x.rate === 0) return '';
  const parts = [
    ...(x.gravity > 0 ? [g3(x.gravity)] : []),
    ...(x.accel > 0 ? [`${g3(x.accel)}*|qdd|_1`] : []),
    ...(x.rate > 0 ? [`${g3(x.rate)}*|qd|_1^2`] : []),
  ];
  return `   # |error| <= ${parts.join(' + ')}`;
}

export function textReport(r: DerivationReport): string {
  if (r.floating) return floatingText(r);
  const lines: string[] = [];
  const sig = r.significance;
  lines.push(
    `# ${r.name || 'robot'}: ${r.n} joints (${r.jointTypes}), ${conventionText(r.convention)}, inertia about the ${r.inertiaFrame}`,
    ...(r.coupling ? [`# ${r.coupling}`] : []),
  );
  const abs = r.coordinates;
  lines.push(
    abs
      ? `# in the absolute angles phi of the chains of parallel axes: tau = A^T tauphi${r.friction ? ' + F(qd)' : ''}, tauphi = D(phi) phidd + C(phi, phid) phid + G(phi); route: ${r.method}; ${r.terms} terms`
      : `# tau = D(q) qdd + C(q, qd) qd + G(q)${r.friction ? ' + F(qd)' : ''}; S1 = sin(q1), C1 = cos(q1); route: ${r.method}; ${r.terms} terms`,
  );
  if (sig)
    lines.push(
      `# significance ${sig.eps}: the terms of D, c and G below ${sig.eps} of their entry's largest magnitude over the joint ranges are dropped, the c_ijk are those of the printed D (filtered again; one equal to +-an earlier one is written by its name), tau is written by the names of its entries; "|error| <=" bounds the difference from the full model over the ranges; eval, simulate and codegen use the full model`,
    );
  if (abs) {
    lines.push('', '## Absolute angles (phid, phidd their rates; S123 = sin(q1 + q2 + q3))');
    abs.angles.forEach((a, i) => lines.push(`phi${i + 1} = ${a.text}`));
  }
  lines.push('', '## Equations of motion');
  if (abs) r.tau.forEach((e, i) => lines.push(`tau${i + 1} = ${e.text}`));
  r.equations.forEach((e, i) =>
    lines.push(`${abs ? 'tauphi' : 'tau'}${i + 1} = ${e.text}${torqueNote(sig?.tau[i])}`),
  );
  const inPhi = abs ? ' in phi' : '';
  lines.push('', `## Inertia matrix D${inPhi} (symmetric; upper triangle)`);
  for (let i = 0; i < r.n; i++)
    for (let k = i; k < r.n; k++)
      lines.push(`D${i + 1}${k + 1} = ${r.D[i]![k]!.text}${droppedNote(sig?.D[i]![k])}`);
  lines.push('', `## Christoffel symbols c_ijk${inPhi} (nonzero, j <= k; c_ijk = c_ikj)`);
  for (let i = 0; i < r.n; i++) {
    for (let j = 0; j < r.n; j++) {
      for (let k = j; k < r.n; k++) {
        const c = r.christoffel[i]![j]![k]!.text;
        if (c !== '0' || (sig?.christoffel[i]![j]![k]!.bound ?? 0) > 0)
          lines.push(`c${i + 1}${j + 1}${k + 1} = ${c}${christoffelNote(sig, i, j, k)}`);
      }
    }
  }
  lines.push('', `## Gravity vector G${inPhi}`);
  r.G.forEach((g, i) => lines.push(`G${i + 1} = ${g.text}${droppedNote(sig?.G[i])}`));
  if (r.friction) {
    lines.push('', '## Friction F(qd) = Fv qd + Fc sign(qd)');
    r.friction.forEach((f, i) => lines.push(`F${i + 1} = ${f.text}`));
  }
  lines.push('', `## Transform T0${r.n} (rows)`);
  for (const row of r.T0[r.n - 1]!) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
  for (const f of r.frames ?? []) {
    const on = f.link === 0 ? 'the base' : `link ${f.link}`;
    lines.push('', `## Frame ${f.name} (on ${on}): pose T0F (rows)`);
    for (const row of f.T) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
    lines.push(
      '',
      `## Frame ${f.name}: Jacobian J (base axes, about the frame's origin; rows vx vy vz wx wy wz)`,
    );
    for (const row of f.J) lines.push(`[ ${row.map((x) => x.text).join(', ')} ]`);
  }
  return lines.join('\n') + '\n';
}

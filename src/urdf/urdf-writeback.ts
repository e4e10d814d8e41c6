/**
 * A robot's bodies written back into the URDF it was imported from (issue 34 part 1): the
 * user's own file, every byte kept (links, joints, names, fixed joints, visuals, collisions,
 * meshes, limits, transmissions, `<gazebo>`, comments, spacing) except
 * - each moving link's `<inertial>`: the robot's body, moved from its dynagen frame into the
 *   link's frame (x_link = R x_i + p, I_link = R I_i Rᵀ; about the centre of mass, in the axes
 *   of the file's own `<inertial><origin rpy>` where it has one);
 * - the `<inertial>` of each link that import merged into that body (fixed-joint children,
 *   joints locked at 0): removed, an XML comment in its place naming the body it joined;
 * - each joint's `<dynamics damping friction>` (viscous and Coulomb friction) and
 *   `<dynagen:rotor_inertia value>` (the actuator inertia, dynagen's extension), where they
 *   differ from the file's.
 * An element whose numbers are the file's own is left as it is, so a robot exported unchanged
 * is its file. The robot's geometry must be the file's (checked: the file imported again gives
 * the same joints); where it is not, `identifiedUrdf` writes a new URDF instead and says why.
 */
import { importUrdf, type ImportedBody } from './urdf-import';
import { exportNumericUrdf } from './urdf-export';
import { matMul, matVec, transpose } from './mat3';
import {
  rpyMatrix,
  numericRobot,
  type Mat3n,
  type NumericRobot,
  type Vec3n,
} from '../numeric/numeric-robot';
import { parseRobotOrThrow } from '../robot/parse';
import type { RobotModel, RobotSource } from '../robot/types';
import {
  applyEdits,
  indentOf,
  xmlAttrText,
  xmlSpans,
  type TextEdit,
  type XmlSpan,
} from './xml-spans';

/** dynagen's namespace for its URDF extension elements (as urdf-export.ts writes it). */
export const DYNAGEN_XMLNS = 'https://dynagen.invalid/urdf';

export interface IdentifiedUrdf {
  readonly urdf: string;
  /** the user's file with the bodies written into it, or a new file */
  readonly writtenBack: boolean;
  /** why a new file was written where the robot came from one */
  readonly note?: string;
}

/**
 * `robot`'s numbers as a URDF: written back into `model.source` where the robot came from a
 * URDF with the same geometry, else a new URDF (urdf-export.ts) with a note saying why.
 */
export function identifiedUrdf(model: RobotModel, robot: NumericRobot): IdentifiedUrdf {
  if (!model.source) return { urdf: exportNumericUrdf(model, robot), writtenBack: false };
  // the file imported once: for the check and for the write-back
  const imported = importUrdf(model.source.text, model.source.import);
  const differs = geometryDifference(model, imported);
  if (differs)
    return {
      urdf: exportNumericUrdf(model, robot),
      writtenBack: false,
      note: `the robot's geometry is no longer its source file's (${differs}): written as a new URDF`,
    };
  return { urdf: writeBackUrdf(model.source, robot, imported), writtenBack: true };
}

/**
 * Where the robot's geometry differs from the one its source file imports to (the field), or
 * undefined: joint types, parents, DH rows or urdf joints (relative 10⁻¹²).
 */
export function geometryDifference(
  model: RobotModel,
  imported = importUrdf(model.source!.text, model.source!.import),
): string | undefined {
  const again = numericRobot(parseRobotOrThrow(imported.doc));
  const mine = numericRobot(model);
  if (again.convention !== mine.convention) return 'convention';
  if (again.links.length !== mine.links.length) return 'the number of links';
  const near = (a: number, b: number) => Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(a));
  const nearAll = (a: readonly number[], b: readonly number[]) => a.every((x, k) => near(x, b[k]!));
  for (let i = 0; i < mine.links.length; i++) {
    const a = again.links[i]!;
    const b = mine.links[i]!;
    const at = `links[${i}]`;
    if (again.parents[i] !== mine.parents[i]) return `${at}.parent`;
    if (a.type !== b.type) return `${at}.type`;
    for (const k of ['theta', 'd', 'a', 'alpha'] as const)
      if (!near(a[k], b[k])) return `${at}.${k}`;
    if (!a.origin !== !b.origin) return `${at}.xyz`;
    if (a.origin && b.origin) {
      if (!nearAll(a.origin.xyz, b.origin.xyz)) return `${at}.xyz`;
      if (!nearAll(a.origin.F.flat(), b.origin.F.flat())) return `${at}.rpy`;
      if (!nearAll(a.origin.axis, b.origin.axis)) return `${at}.axis`;
    }
  }
  return undefined;
}

/** A number as written into the file: the shortest text that reads back as the same double. */
const num = (x: number): string => (Object.is(x, -0) ? '0' : String(x));

/**
 * The source file with `robot`'s bodies, friction and rotor inertias written into it. The
 * robot's links are the file's imported with `source.import` (identifiedUrdf checks that).
 */
export function writeBackUrdf(
  source: RobotSource,
  robot: NumericRobot,
  imported = importUrdf(source.text, source.import),
): string {
  const text = source.text;
  const own = numericRobot(parseRobotOrThrow(imported.doc));
  const root = xmlSpans(text);
  const byName = (tag: string) =>
    new Map(
      root.children
        .filter((c) => c.name === tag && c.attrs.has('name'))
        .map((c) => [c.attrs.get('name')!.value, c] as const),
    );
  const links = byName('link');
  const joints = byName('joint');
  const edits: TextEdit[] = [];
  let rotorWritten = false;
  imported.bodies.forEach((b, i) => {
    const l = robot.links[i]!;
    // a body as the file has it stays as the file writes it
    const changed = !sameBody(l, own.links[i]!);
    const span = links.get(b.link);
    if (span && changed) edits.push(...inertialEdits(text, span, b, l));
    for (const m of changed ? b.merged : []) {
      const inertial = links.get(m)?.children.find((c) => c.name === 'inertial');
      if (inertial)
        edits.push({
          start: inertial.start,
          end: inertial.end,
          text: `<!-- dynagen: this link's inertial is identified as part of the body of link "${escapeComment(b.link)}" (joint "${escapeComment(b.joint)}"), into which it is fixed -->`,
        });
    }
    const js = joints.get(b.joint);
    if (js) {
      const e = jointEdits(text, js, l);
      edits.push(...e.edits);
      rotorWritten ||= e.rotorAdded;
    }
  });
  if (rotorWritten && !root.attrs.has('xmlns:dynagen')) {
    // the robot's start tag: the namespace of the rotor inertia elements, after its name
    const at = root.attrs.get('name')?.end ?? root.start + '<robot'.length;
    edits.push({ start: at, end: at, text: ` xmlns:dynagen="${DYNAGEN_XMLNS}"` });
  }
  return applyEdits(text, edits);
}

/** The body's mass, centre of mass and tensor as the file's own (bit for bit). */
function sameBody(a: NumericRobot['links'][number], b: NumericRobot['links'][number]): boolean {
  return (
    a.mass === b.mass &&
    a.com.every((x, k) => x === b.com[k]) &&
    a.inertiaCom.every((r, k) => r.every((x, c) => x === b.inertiaCom[k]![c]))
  );
}

function escapeComment(s: string): string {
  return s.replace(/--/g, '- -');
}

/** The indentation one level deeper than `parent`'s, as the file indents (two spaces if unseen). */
function childIndent(text: string, parent: XmlSpan): string {
  const own = indentOf(text, parent).indent;
  const child = parent.children[0];
  if (child) {
    const c = indentOf(text, child);
    if (text[c.lineStart - 1] === '\n' && c.indent.length > own.length) return c.indent;
  }
  return own + '  ';
}

/** The edits that make link `span`'s inertial the body `l` (in dynagen link frame `b.frameInLink`). */
function inertialEdits(
  text: string,
  span: XmlSpan,
  b: ImportedBody,
  l: NumericRobot['links'][number],
): TextEdit[] {
  const { R, p } = b.frameInLink;
  const com = matVec(R, l.com as Vec3n);
  let I: Mat3n = matMul(matMul(R, l.inertiaCom as Mat3n), transpose(R));
  const old = span.children.find((c) => c.name === 'inertial');
  const oldOrigin = old?.children.find((c) => c.name === 'origin');
  // the file's own principal axes, where it gives them: the tensor in those axes
  const rpyText = oldOrigin?.attrs.get('rpy')?.value.trim();
  const rpy = rpyText ? (rpyText.split(/\s+/).map(Number) as unknown as Vec3n) : undefined;
  if (rpy && rpy.length === 3 && rpy.every(Number.isFinite) && rpy.some((x) => x !== 0)) {
    const Ro = rpyMatrix(rpy);
    I = matMul(matMul(transpose(Ro), I), Ro);
  }
  const xyz = [com[0] + p[0], com[1] + p[1], com[2] + p[2]];
  const values: Record<string, Record<string, string>> = {
    origin: { xyz: xyz.map(num).join(' ') },
    mass: { value: num(l.mass) },
    inertia: {
      ixx: num(I[0][0]),
      ixy: num(I[0][1]),
      ixz: num(I[0][2]),
      iyy: num(I[1][1]),
      iyz: num(I[1][2]),
      izz: num(I[2][2]),
    },
  };
  const mass = old?.children.find((c) => c.name === 'mass');
  const inertia = old?.children.find((c) => c.name === 'inertia');
  if (old && oldOrigin && mass && inertia) {
    // the file's elements kept, their values replaced in place (attribute order, spacing)
    return [
      ...attrEdits(oldOrigin, values.origin!),
      ...attrEdits(mass, values.mass!),
      ...attrEdits(inertia, values.inertia!),
    ];
  }
  const nl = newline(text);
  const inner = old ? childIndent(text, old) : childIndent(text, span) + '  ';
  const outer = old ? indentOf(text, old).indent : childIndent(text, span);
  const attrs = (o: Record<string, string>) =>
    Object.entries(o)
      .map(([k, v]) => ` ${k}="${v}"`)
      .join('');
  const body = [
    '<inertial>',
    `${inner}<origin${attrs(values.origin!)} rpy="${rpyText ? xmlAttrText(rpyText) : '0 0 0'}"/>`,
    `${inner}<mass${attrs(values.mass!)}/>`,
    `${inner}<inertia${attrs(values.inertia!)}/>`,
    `${outer}</inertial>`,
  ].join(nl);
  if (old) return [{ start: old.start, end: old.end, text: body }];
  if (span.selfClosing) {
    // <link name="x"/> → <link name="x"> <inertial>…</inertial> </link>
    const own = indentOf(text, span).indent;
    const open = text.slice(span.start, span.closeStart).replace(/\s*$/, '');
    return [
      { start: span.start, end: span.end, text: `${open}>${nl}${outer}${body}${nl}${own}</link>` },
    ];
  }
  return [{ start: span.openEnd, end: span.openEnd, text: `${nl}${outer}${body}` }];
}

/** The file's line ending. */
const newline = (text: string): string => (text.includes('\r\n') ? '\r\n' : '\n');

/** The edits that give element `e` these attribute values: each replaced in place, or added. */
function attrEdits(e: XmlSpan, values: Readonly<Record<string, string>>): TextEdit[] {
  const edits: TextEdit[] = [];
  let added = '';
  for (const [k, v] of Object.entries(values)) {
    const a = e.attrs.get(k);
    if (a) edits.push({ start: a.start, end: a.end, text: `${k}="${v}"` });
    else added += ` ${k}="${v}"`;
  }
  if (added) {
    const at = [...e.attrs.values()].reduce(
      (x, a) => Math.max(x, a.end),
      e.start + 1 + e.name.length,
    );
    edits.push({ start: at, end: at, text: added });
  }
  return edits;
}

/** The edits that give joint `span` the link's friction and rotor inertia, where they differ. */
function jointEdits(
  text: string,
  span: XmlSpan,
  l: NumericRobot['links'][number],
): { edits: TextEdit[]; rotorAdded: boolean } {
  const edits: TextEdit[] = [];
  const nl = newline(text);
  const indent = childIndent(text, span);
  const own = indentOf(text, span).indent;
  const inserts: string[] = [];
  /** the attributes of e whose numbers differ from the file's (a missing one counts as 0) */
  const changed = (e: XmlSpan, values: Readonly<Record<string, number>>) =>
    Object.fromEntries(
      Object.entries(values)
        .filter(([k, x]) => Number(e.attrs.get(k)?.value ?? 0) !== x)
        .map(([k, x]) => [k, num(x)]),
    );
  const dyn = span.children.find((c) => c.name === 'dynamics');
  if (dyn) edits.push(...attrEdits(dyn, changed(dyn, { damping: l.viscous, friction: l.coulomb })));
  else if (l.viscous !== 0 || l.coulomb !== 0)
    inserts.push(`<dynamics damping="${num(l.viscous)}" friction="${num(l.coulomb)}"/>`);
  const rotor = span.children.find((c) => c.name === 'dynagen:rotor_inertia');
  let rotorAdded = false;
  if (rotor) edits.push(...attrEdits(rotor, changed(rotor, { value: l.Ia })));
  else if (l.Ia !== 0) {
    inserts.push(`<dynagen:rotor_inertia value="${num(l.Ia)}"/>`);
    rotorAdded = true;
  }
  // (a joint always has children: <parent> and <child>)
  if (inserts.length > 0 && !span.selfClosing) {
    // before </joint>, on lines of their own at the children's indentation
    let at = span.closeStart;
    while (at > span.openEnd && (text[at - 1] === ' ' || text[at - 1] === '\t')) at--;
    const lineStart = text[at - 1] === '\n';
    edits.push({
      start: at,
      end: at,
      text:
        (lineStart ? '' : nl) +
        inserts.map((s) => `${indent}${s}${nl}`).join('') +
        (lineStart ? '' : own),
    });
  }
  return { edits, rotorAdded };
}

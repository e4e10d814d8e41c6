/**
 * A large function's body in parts (issue 32 part 4, compile time). gcc's register allocation
 * and combiner grow faster than linearly with a basic block: the 29-joint G1's dtau, 10,600
 * statements of straight-line code, took 116 s at -O2 as one function and 15 s as 36 parts of
 * 300 statements, each a function of its own. The statements are kept in order; a temporary
 * made in one part and read in a later one goes through a workspace array: stored at the end
 * of the part that makes it, loaded at the start of each part that reads it. Slots are reused
 * once a temporary's last reader has run (interval colouring of the parts).
 *
 * Small functions are written whole (below PART_FROM statements), so that their code, and the
 * speed of τ, M and fd the benchmarks hold, is what it was.
 */

import { outputOf, type Unit } from './backend';

/** Statements from which a function is split (τ, M and fd of a 30-joint humanoid stay whole). */
export const PART_FROM = 2500;
/** Statements per part. */
export const PART_SIZE = 300;

/** A workspace on the stack up to this many scalars (256 KB of doubles), else on the heap. */
export const STACK_SLOTS = 32_768;

/** One statement: a temporary's definition, or a result written to an output. */
export interface Statement {
  /** the temporary it defines (`t12`), if any */
  readonly defines?: string;
  /** the expression, whose temporaries are read */
  readonly expression: string;
  /** its index: among the temporaries (defines) or the results */
  readonly index: number;
}

export interface Part {
  readonly statements: readonly Statement[];
  /** temporaries of earlier parts this part reads: [name, slot] */
  readonly loads: readonly (readonly [string, number])[];
  /** temporaries this part makes that later parts read: [name, slot] */
  readonly stores: readonly (readonly [string, number])[];
}

export interface Parts {
  readonly parts: readonly Part[];
  /** the workspace's length */
  readonly slots: number;
}

const TEMP = /\bt\d+\b/g;

/**
 * A body's statements in order: each temporary's definition, and each result as soon as the
 * last temporary it reads is made. A result's operands then die where it is stored, not at
 * the end of the function: written last, every result's operands stay live (in registers, or
 * spilled) until then, and the Panda's tau_derivatives ran 10% slower so (1.73 against
 * 1.56 µs at -O2, the best of six alternating runs). The outputs are therefore written
 * before the function ends and must not overlap its inputs (the C and C++ headers say so).
 * `temps`: [name, expression] in order; `results`: the outputs' expressions in order.
 */
export function bodyStatements(
  temps: readonly (readonly [string, string])[],
  results: readonly string[],
): Statement[] {
  const at = new Map<string, number>();
  temps.forEach(([t], k) => at.set(t, k));
  // the results to write after temporary k (−1: before any)
  const after = new Map<number, Statement[]>();
  results.forEach((expression, index) => {
    let last = -1;
    for (const t of expression.match(TEMP) ?? []) last = Math.max(last, at.get(t) ?? -1);
    let list = after.get(last);
    if (!list) after.set(last, (list = []));
    list.push({ expression, index });
  });
  const out: Statement[] = [...(after.get(-1) ?? [])];
  temps.forEach(([t, e], index) => {
    out.push({ defines: t, expression: e, index });
    out.push(...(after.get(index) ?? []));
  });
  return out;
}

/** The body (bodyStatements) split into parts, or undefined when it is small enough to stay whole. */
export function splitBody(
  statements: readonly Statement[],
  from = PART_FROM,
  size = PART_SIZE,
): Parts | undefined {
  if (statements.length <= from) return undefined;
  const chunks: Statement[][] = [];
  for (let k = 0; k < statements.length; k += size) chunks.push(statements.slice(k, k + size));
  const madeIn = new Map<string, number>();
  chunks.forEach((c, p) => c.forEach((s) => s.defines && madeIn.set(s.defines, p)));
  // each crossing temporary's readers (the parts after its own that read it)
  const readers = new Map<string, number[]>();
  const reads: string[][] = chunks.map((c, p) => {
    const here = new Set<string>();
    for (const s of c)
      for (const t of s.expression.match(TEMP) ?? []) {
        const made = madeIn.get(t);
        if (made !== undefined && made !== p) here.add(t);
      }
    for (const t of here) {
      let r = readers.get(t);
      if (!r) readers.set(t, (r = []));
      r.push(p);
    }
    return [...here];
  });
  // interval colouring: a slot is free again after its temporary's last reader
  const slot = new Map<string, number>();
  const free: number[] = [];
  let slots = 0;
  const endsAt: string[][] = chunks.map(() => []);
  chunks.forEach((c, p) => {
    for (const s of c) {
      const t = s.defines;
      if (t === undefined || !readers.has(t)) continue;
      const k = free.pop() ?? slots++;
      slot.set(t, k);
      endsAt[Math.max(...readers.get(t)!)]!.push(t);
    }
    // (a slot freed here is reused by the next part's stores, after this part's loads)
    for (const t of endsAt[p]!) free.push(slot.get(t)!);
  });
  const parts = chunks.map((c, p): Part => ({
    statements: c,
    loads: reads[p]!.map((t) => [t, slot.get(t)!] as const),
    stores: c.flatMap((s) =>
      s.defines !== undefined && slot.has(s.defines)
        ? [[s.defines, slot.get(s.defines)!] as const]
        : [],
    ),
  }));
  return { parts, slots };
}

/**
 * The macro a part is declared with (`${NAME}_PART`): a function the compiler keeps apart, not
 * inlined; `storage` before it (C's parts are `static`; C++'s are templates in `detail`).
 */
export function partMacro(name: string, storage: '' | 'static '): string[] {
  const M = `${name.toUpperCase()}_PART`;
  return [
    '/* the parts of a large function: kept apart, so that each compiles as a small one */',
    '#if defined(__GNUC__)',
    `#define ${M} ${storage}__attribute__((noinline))`,
    '#elif defined(_MSC_VER)',
    `#define ${M} ${storage}__declspec(noinline)`,
    '#else',
    `#define ${M}${storage === '' ? '' : ` ${storage.trim()}`}`,
    '#endif',
  ];
}

/**
 * A part's body in C or C++ (`scalar` double or S): every argument and the workspace cast to
 * void, the crossing temporaries loaded, its statements, the ones later parts read stored.
 */
export function partBody(u: Unit, part: Part, scalar: string): string[] {
  const names = [...u.args, ...u.outs.map((x) => x.name), 'scratch'];
  // an earlier part's temporary is read from the workspace where it is used (a local loaded
  // at the start would be live through the whole part: gcc's register allocation, most of the
  // compile time, grows with what is live at once); one read by a later part is stored as soon
  // as it is made
  const loaded = new Map(part.loads.map(([t, s]) => [t, `scratch[${s}]`]));
  const stored = new Map(part.stores);
  const read = (e: string) => (loaded.size === 0 ? e : e.replace(TEMP, (t) => loaded.get(t) ?? t));
  return [
    `  ${names.map((a) => `(void)${a};`).join(' ')}`,
    ...part.statements.flatMap((st) => {
      if (st.defines) {
        const slot = stored.get(st.defines);
        return [
          `  const ${scalar} ${st.defines} = ${read(st.expression)};`,
          ...(slot === undefined ? [] : [`  scratch[${slot}] = ${st.defines};`]),
        ];
      }
      const { out, index } = outputOf(u, st.index);
      return [`  ${out.name}[${index}] = ${read(st.expression)};`];
    }),
  ];
}

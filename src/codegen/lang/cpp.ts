/**
 * The C++ backend (issue 22): one header-only C++17 file, the functions as templates on the
 * scalar type S in `namespace NAME`, so that the same code runs on double, float, CppAD's
 * AD<double>, autodiff's dual numbers or Ceres jets. The arguments are the C backend's
 * (inputs, p, then the outputs, matrices row-major); `using std::sin` and friends let a
 * scalar type's own sin, cos and sqrt be found by argument-dependent lookup; constants are
 * written S(x), so S needs a constructor from double and + − * / of two S only; sgn needs
 * S's < and >. When <Eigen/Core> is included first, overloads take Eigen::Ref vectors and
 * (column-major, any) matrices, checking sizes with eigen_assert.
 */
import type { Syntax } from '../straight-line';
import type { GeneratedFunctions } from '../functions';
import {
  argSize,
  header,
  literal,
  outputOf,
  unitLines,
  units,
  type CodeOptions,
  type GeneratedFile,
  type LanguageBackend,
  type Unit,
} from './backend';
import { cCheck, OVERLAP } from './c';
import { bodyStatements, partBody, partMacro, splitBody, STACK_SLOTS, type Parts } from './parts';

const SYNTAX: Syntax = {
  input: (a, i) => `${a}[${i}]`,
  constant: (x) => `S(${literal(x)})`,
  call: (fn, a) => (fn === 'sign' ? `detail::sgn(${a})` : `${fn}(${a})`),
  temp: (k) => `t${k}`,
};

/**
 * Names the namespace cannot take: C++'s keywords, and what C++ or its C library declare
 * in the global namespace (a namespace `random` clashes with POSIX random()).
 */
const TAKEN = new Set(
  (
    'alignas alignof and and_eq asm auto bitand bitor bool break case catch char char16_t ' +
    'char32_t char8_t class compl concept const consteval constexpr constinit const_cast ' +
    'continue co_await co_return co_yield decltype default delete do double dynamic_cast else ' +
    'enum explicit export extern false float for friend goto if inline int long mutable ' +
    'namespace new noexcept not not_eq nullptr operator or or_eq private protected public ' +
    'register reinterpret_cast requires return short signed sizeof static static_assert ' +
    'static_cast struct switch template this thread_local throw true try typedef typeid ' +
    'typename union unsigned using virtual void volatile wchar_t while xor xor_eq ' +
    'std detail Eigen main abs div exit free malloc rand random srand system time clock ' +
    'signal index select read write open close sin cos tan asin acos atan atan2 sqrt exp ' +
    'log pow floor ceil fabs fmod round trunc'
  ).split(' '),
);

/** Why `name` cannot be the namespace, or undefined when it can. */
export function cppNameProblem(name: string): string | undefined {
  return TAKEN.has(name)
    ? `"${name}" is taken in C++ (a keyword or a C library name): choose another for the namespace`
    : undefined;
}

function cppCode(g: GeneratedFunctions, o: CodeOptions): GeneratedFile[] {
  const N = o.name;
  const problem = cppNameProblem(N);
  if (problem) throw new RangeError(`name ${problem}`);
  const n = g.n;
  const np = g.params.length;
  const all = units(g, o.functions);
  const args = (
    u: Unit,
    input: (a: string) => string,
    output: (x: Unit['outs'][number]) => string,
  ) => [...u.args.map(input), ...u.outs.map(output)].join(', ');
  let split = false;
  const fns = all.map((u) => {
    const { temps, results, checks } = unitLines(u, SYNTAX);
    // a large function in parts (parts.ts), as the C backend writes it
    const statements = bodyStatements(temps, results);
    const parts = u.check ? undefined : splitBody(statements, o.parts?.from, o.parts?.size);
    if (parts) {
      split = true;
      return cppParts(N, u, parts, args, o.parts?.stack ?? STACK_SLOTS);
    }
    const text = [...temps.map((t) => t[1]), ...results, ...checks].join(' ');
    const unused = u.args.filter((a) => !new RegExp(`\\b${a}\\[`).test(text));
    const trig = ['sin', 'cos', 'sqrt'].filter((f) => new RegExp(`\\b${f}\\(`).test(text));
    return [
      `/* ${u.doc} */`,
      'template <class S>',
      `${u.check ? 'int' : 'void'} ${u.name}(${args(
        u,
        (a) => `const S *${a}`,
        (x) => `S *${x.name}`,
      )}) {`,
      ...(trig.length > 0 ? [`  ${trig.map((f) => `using std::${f};`).join(' ')}`] : []),
      ...[...unused, ...(results.length === 0 ? u.outs.map((x) => x.name) : [])].map(
        (a) => `  (void)${a};`,
      ),
      ...statements.map((st) => {
        if (st.defines) return `  const S ${st.defines} = ${st.expression};`;
        const { out, index } = outputOf(u, st.index);
        return `  ${out.name}[${index}] = ${st.expression};`;
      }),
      ...(u.check ? cCheck(u, checks, 'S') : []),
      '}',
    ].join('\n');
  });
  const eigen = all.map((u) => {
    const vec = (a: string) =>
      `const Eigen::Ref<const Eigen::Matrix<T<S>, Eigen::Dynamic, 1>> &${a}`;
    const size = (a: string) =>
      a === 'p' ? 'np' : a === 'ps' ? 'nps' : a in u.sizes ? String(argSize(g, u, a)) : 'n';
    const matrixOuts = u.outs.filter((x) => x.matrix);
    // (Eigen has no row-major matrix of one column)
    const rowMajor = (x: Unit['outs'][number]) =>
      `Eigen::Matrix<S, ${x.rows}, ${x.cols}, ${x.cols === 1 ? 'Eigen::ColMajor' : 'Eigen::RowMajor'}>`;
    return [
      `/* ${u.name} on Eigen vectors; matrices in any Eigen storage order */`,
      'template <class S = double>',
      `${u.check ? 'int' : 'void'} ${u.name}(${args(u, vec, (x) =>
        x.matrix
          ? `Eigen::Ref<Eigen::Matrix<T<S>, Eigen::Dynamic, Eigen::Dynamic>> ${x.name}`
          : `Eigen::Ref<Eigen::Matrix<T<S>, Eigen::Dynamic, 1>> ${x.name}`,
      )}) {`,
      ...u.args.map((a) => `  eigen_assert(${a}.size() == ${size(a)});`),
      ...u.outs.map((x) =>
        x.matrix
          ? `  eigen_assert(${x.name}.rows() == ${x.rows} && ${x.name}.cols() == ${x.cols});`
          : `  eigen_assert(${x.name}.size() == ${x.roots.length});`,
      ),
      ...matrixOuts.map((x) => `  ${rowMajor(x)} ${x.name}_rows;`),
      // qualified: inside M's overload, `M` is the parameter
      `  ${u.check ? 'const int status = ' : ''}${N}::${u.name}<S>(${[
        ...u.args.map((a) => `${a}.data()`),
        ...u.outs.map((x) => (x.matrix ? `${x.name}_rows.data()` : `${x.name}.data()`)),
      ].join(', ')});`,
      ...matrixOuts.map((x) => `  ${x.name} = ${x.name}_rows;`),
      ...(u.check ? ['  return status;'] : []),
      '}',
    ].join('\n');
  });
  const guard = `${N.toUpperCase()}_DYNAMICS_HPP`;
  const head = header(g, o, ' *').replace(/^ \*/, '/*');
  const names = np > 0 ? g.params.map((s) => `"${s}"`).join(', ') : 'nullptr';
  const content = [
    `${head}\n * ${OVERLAP}\n *\n * C++17, header only: the functions are templates on the scalar type S (see the top of\n * the namespace); include <Eigen/Core> before this file for the Eigen overloads.\n */`,
    `#ifndef ${guard}`,
    `#define ${guard}`,
    '#include <cmath>',
    ...(split ? ['#include <vector>'] : []),
    '',
    `namespace ${N} {`,
    '',
    `constexpr int n = ${n};`,
    `constexpr int np = ${np};`,
    ...(g.grouping ? [`constexpr int nps = ${g.robot.params.length};`] : []),
    `inline const char *const *param_names() {`,
    `  static const char *const names[] = {${names}};`,
    '  return names;',
    '}',
    '',
    ...(split ? [...partMacro(N, ''), ''] : []),
    'namespace detail {',
    '/* sgn x: -1, 0 or 1 (Coulomb friction), for any ordered S */',
    'template <class S>',
    'inline S sgn(const S &x) {',
    '  return x > S(0) ? S(1) : (x < S(0) ? S(-1) : S(0));',
    '}',
    '} // namespace detail',
    '',
    fns.join('\n\n'),
    '',
    '#if defined(EIGEN_WORLD_VERSION)',
    '} // namespace ' + N,
    '#include <type_traits>',
    `namespace ${N} {`,
    '/* S from the call (tau<ceres::Jet<double, 6>>(...)), double when not given */',
    'template <class S>',
    'using T = typename std::enable_if<true, S>::type;',
    '',
    eigen.join('\n\n'),
    '#endif',
    '',
    `} // namespace ${N}`,
    '#endif',
    '',
  ].join('\n');
  return [{ name: `${N}.hpp`, content }];
}

/**
 * A large unit as its parts (parts.ts), templates in `detail`, and the function that runs
 * them over one workspace (the temporaries that cross from a part to a later one).
 */
function cppParts(
  ns: string,
  u: Unit,
  p: Parts,
  args: (
    u: Unit,
    input: (a: string) => string,
    output: (x: Unit['outs'][number]) => string,
  ) => string,
  stack: number,
): string {
  const names = [...u.args, ...u.outs.map((x) => x.name), 'scratch'];
  const partName = (k: number) => `${u.name}_part${k}`;
  const N = `${ns.toUpperCase()}_PART`;
  const parts = p.parts.map((part, k) => {
    const text = part.statements.map((st) => st.expression).join(' ');
    const trig = ['sin', 'cos', 'sqrt'].filter((f) => new RegExp(`\\b${f}\\(`).test(text));
    return [
      'template <class S>',
      `${N} void ${partName(k)}(${args(
        u,
        (a) => `const S *${a}`,
        (x) => `S *${x.name}`,
      )}, S *scratch) {`,
      ...(trig.length > 0 ? [`  ${trig.map((f) => `using std::${f};`).join(' ')}`] : []),
      ...partBody(u, part, 'S'),
      '}',
    ].join('\n');
  });
  const slots = Math.max(1, p.slots);
  const work =
    slots > stack
      ? [`  std::vector<S> work(${slots});`, '  S *scratch = work.data();']
      : [`  S scratch[${slots}];`];
  return [
    'namespace detail {',
    ...parts,
    '} // namespace detail',
    `/* ${u.doc} */`,
    'template <class S>',
    `void ${u.name}(${args(
      u,
      (a) => `const S *${a}`,
      (x) => `S *${x.name}`,
    )}) {`,
    ...work,
    ...p.parts.map((_, k) => `  detail::${partName(k)}<S>(${names.join(', ')});`),
    '}',
  ].join('\n\n');
}

export const cpp: LanguageBackend = { files: cppCode };

/**
 * The robot editor: robot settings, the DH table (one row per link, add / remove /
 * reorder), and the table of numbers for the symbols. Every input has a label, invalid
 * cells are marked at once with the message beside them, the rest keeps working.
 */
import { cellText } from './cell-number';
import { el } from './dom';
import {
  addLink,
  cloneDoc,
  getLinkField,
  ALL_LINK_FIELDS,
  linkFields,
  moveLink,
  removeLink,
  setLinkField,
  valueRows,
  type RobotDoc,
} from './form-model';

export interface FormCallbacks {
  /** The document changed; `structural` when rows were added, removed or moved. */
  onChange(doc: RobotDoc, structural: boolean): void;
}

const FIELD_LABEL: Record<string, string> = Object.fromEntries(
  ALL_LINK_FIELDS.map(([f, l]) => [f, l]),
);

export class FormView {
  private doc: RobotDoc;
  private readonly inputs = new Map<string, HTMLInputElement | HTMLSelectElement>();
  private readonly errorSpans = new Map<string, HTMLElement>();
  /** The symbols the values table shows (undefined: not drawn for the current document). */
  private valuesKey: string | undefined;

  constructor(
    private readonly root: HTMLElement,
    private readonly valuesRoot: HTMLElement,
    doc: RobotDoc,
    private readonly callbacks: FormCallbacks,
  ) {
    this.doc = cloneDoc(doc);
    this.render();
  }

  get current(): RobotDoc {
    return this.doc;
  }

  load(doc: RobotDoc): void {
    this.doc = cloneDoc(doc);
    this.render();
  }

  /**
   * Marks the cells named in `errors` (JSON path → message) and clears the others; cells
   * in `warnings` (inertials no body can have: they still derive) are marked apart, their
   * messages listed under the table.
   */
  showErrors(errors: Map<string, string>, warnings: Map<string, string> = new Map()): void {
    for (const [path, input] of this.inputs) {
      const msg = errors.get(path);
      const span = this.errorSpans.get(path);
      input.classList.toggle('invalid', msg !== undefined);
      input.setAttribute('aria-invalid', msg !== undefined ? 'true' : 'false');
      const warning = msg === undefined ? warnings.get(path) : undefined;
      input.classList.toggle('suspect', warning !== undefined);
      if (span) span.textContent = msg ?? '';
      if (warning !== undefined) input.dataset.warning = warning;
      else delete input.dataset.warning;
    }
    const general = [...errors].filter(([p]) => !this.inputs.has(p));
    const box = this.root.querySelector<HTMLElement>('.form-errors');
    if (box) box.textContent = general.map(([p, m]) => (p ? `${p}: ${m}` : m)).join('\n');
    const notes = this.root.querySelector<HTMLElement>('.form-warnings');
    if (notes) notes.textContent = [...new Set(warnings.values())].join('\n');
  }

  private changed(structural: boolean): void {
    if (structural) this.render();
    else this.renderValues();
    this.callbacks.onChange(cloneDoc(this.doc), structural);
  }

  private field(
    path: string,
    label: string,
    value: string,
    onInput: (v: string) => void,
    cls = '',
  ): HTMLElement {
    const id = `f-${path.replace(/[^A-Za-z0-9]+/g, '-')}`;
    const input = el('input', {
      id,
      type: 'text',
      class: `cell ${cls}`,
      value,
      'aria-label': label,
      'aria-describedby': `${id}-err`,
      spellcheck: 'false',
      autocomplete: 'off',
    });
    input.dataset.path = path;
    // a long number reads right at the cell's width; the full text in the tooltip and
    // while the cell is edited (cell-number.ts)
    let full = value;
    const show = () => {
      const shown = cellText(full);
      input.value = shown;
      input.classList.toggle('rounded', shown !== full);
      if (shown !== full) input.title = `${label} = ${full}`;
      else input.removeAttribute('title');
    };
    show();
    input.addEventListener('focus', () => {
      if (input.value !== full) input.value = full;
    });
    input.addEventListener('blur', show);
    input.addEventListener('input', () => {
      full = input.value;
      onInput(input.value);
      this.changed(false);
    });
    const err = el('span', { id: `${id}-err`, class: 'err', role: 'status' });
    this.inputs.set(path, input);
    this.errorSpans.set(path, err);
    return el('div', { class: 'field' }, input, err);
  }

  private select<T extends string>(
    path: string,
    label: string,
    value: T,
    options: readonly (readonly [T, string])[],
    onChange: (v: T) => void,
    /** the table's structure follows (the convention decides its columns) */
    structural = false,
  ): HTMLSelectElement {
    const s = el('select', { 'aria-label': label, id: `f-${path}` });
    for (const [v, text] of options) {
      const o = el('option', { value: v, text });
      if (v === value) o.selected = true;
      s.append(o);
    }
    s.addEventListener('change', () => {
      onChange(s.value as T);
      this.changed(structural);
    });
    this.inputs.set(path, s);
    return s;
  }

  /**
   * A floating base's body (issue 32): its mass, centre of mass and inertia in frame 0, as the
   * links' are; its pose is q1…q7 (x y z qx qy qz qw) of the simulation, not a slider.
   */
  private baseFields(b: Record<string, unknown>): HTMLElement {
    const text = (x: unknown) =>
      typeof x === 'number' ? String(x) : typeof x === 'string' ? x : '0';
    const com = (Array.isArray(b.com) ? b.com : [0, 0, 0]) as unknown[];
    const inertia = (b.inertia ?? {}) as Record<string, unknown>;
    // each group under a visible name (m, COM, I), each field its own too (x, xx, …)
    const group = (name: string, ...fields: HTMLElement[]) =>
      el(
        'span',
        { class: 'base-group' },
        el('span', { class: 'base-name', text: name }),
        ...fields,
      );
    const labelled = (label: string, input: HTMLElement) =>
      el('label', { class: 'base-field' }, label, input);
    const cells: HTMLElement[] = [
      group(
        'm',
        this.field('baseBody.mass', 'Base mass', text(b.mass), (v) => (b.mass = v)),
      ),
      group(
        'COM',
        ...[0, 1, 2].map((k) =>
          labelled(
            'xyz'[k]!,
            this.field(`baseBody.com[${k}]`, `Base COM ${'xyz'[k]}`, text(com[k]), (v) => {
              com[k] = v;
              b.com = com;
            }),
          ),
        ),
      ),
      group(
        'I',
        ...(['xx', 'yy', 'zz', 'xy', 'xz', 'yz'] as const).map((k) =>
          labelled(
            k,
            this.field(`baseBody.inertia.${k}`, `Base I${k}`, text(inertia[k]), (v) => {
              inertia[k] = v;
              b.inertia = inertia;
            }),
          ),
        ),
      ),
    ];
    return el(
      'fieldset',
      { class: 'gravity floating-base', id: 'floating-base' },
      el('legend', {
        text: `Floating base${typeof b.name === 'string' ? ` "${b.name}"` : ''}: mass, COM (frame 0), inertia`,
        title:
          "A free-flying base (Pinocchio's free-flyer): the simulation's q starts with its x y z qx qy qz qw, q̇ with its v and ω in its own axes",
      }),
      ...cells,
    );
  }

  private render(): void {
    this.inputs.clear();
    this.errorSpans.clear();
    const d = this.doc;
    const fields = linkFields(d.convention);
    const settings = el(
      'div',
      { class: 'settings' },
      el(
        'label',
        { for: 'f-name' },
        'Name ',
        this.field('name', 'Robot name', d.name, (v) => (d.name = v), 'wide'),
      ),
      el(
        'label',
        {},
        'Convention ',
        this.select(
          'convention',
          'Convention',
          d.convention,
          [
            ['standard', 'standard DH (Paul)'],
            ['modified', 'modified DH (Craig)'],
            ['urdf', 'URDF joints (xyz, rpy, axis)'],
          ],
          (v) => (d.convention = v),
          true,
        ),
      ),
      el(
        'label',
        {},
        'Inertia about ',
        this.select(
          'inertiaFrame',
          'Inertia tensors about',
          d.inertiaFrame,
          [
            ['com', 'centre of mass'],
            ['origin', 'frame origin'],
          ],
          (v) => (d.inertiaFrame = v),
        ),
      ),
      el(
        'fieldset',
        { class: 'gravity' },
        // a floating robot's gravity is in world axes (its base turns)
        el('legend', {
          text: d.base === 'floating' ? 'Gravity (world frame)' : 'Gravity (base frame)',
        }),
        ...[0, 1, 2].map((k) =>
          this.field(
            `gravity[${k}]`,
            `Gravity ${'xyz'[k]}`,
            d.gravity[k]!,
            (v) => (d.gravity[k] = v),
          ),
        ),
      ),
      ...(d.base === 'floating' && d.baseBody ? [this.baseFields(d.baseBody)] : []),
    );

    const head = el(
      'tr',
      {},
      el('th', { scope: 'col', text: '#' }),
      el('th', { scope: 'col', text: 'joint' }),
      el('th', {
        scope: 'col',
        text: 'parent',
        title: 'the parent link (0: the base); empty, the link before',
      }),
      ...fields.map(([, l]) => el('th', { scope: 'col', text: l })),
      el('th', { scope: 'col', text: 'row' }),
    );
    const body = el('tbody');
    d.links.forEach((link, i) => {
      const p = `links[${i}]`;
      const cells = fields.map(([f]) =>
        el(
          'td',
          {},
          this.field(`${p}.${f}`, `Link ${i + 1} ${FIELD_LABEL[f]}`, getLinkField(link, f), (v) =>
            setLinkField(link, f, v),
          ),
        ),
      );
      const type = this.select(
        `${p}.type`,
        `Link ${i + 1} joint type`,
        link.type,
        [
          ['R', 'R'],
          ['P', 'P'],
        ],
        (v) => (link.type = v),
      );
      // the parent link: empty is the link before (shown as the placeholder)
      const parent = this.field(
        `${p}.parent`,
        `Link ${i + 1} parent (0: the base)`,
        getLinkField(link, 'parent'),
        (v) => setLinkField(link, 'parent', v),
        'parent',
      );
      parent.querySelector('input')!.placeholder = String(i);
      const btn = (label: string, text: string, f: () => void, disabled = false) => {
        const b = el('button', {
          type: 'button',
          class: 'small',
          'aria-label': label,
          title: label,
          text,
        });
        b.disabled = disabled;
        b.addEventListener('click', f);
        return b;
      };
      body.append(
        el(
          'tr',
          link.mimic
            ? { class: 'mimic', title: mimicText(link.mimic) }
            : link.actuated === false
              ? { class: 'passive', title: PASSIVE_TEXT }
              : {},
          el(
            'th',
            { scope: 'row', text: String(i + 1) },
            // a mimic joint (issue 33): it follows another, the equations are in the others
            ...(link.mimic
              ? [
                  el('span', {
                    class: 'mimic-mark',
                    text: ' =',
                    'aria-label': mimicText(link.mimic),
                  }),
                ]
              : []),
            // a passive joint (issue 33): a loop holds it, no motor drives it
            ...(link.actuated === false && !link.mimic
              ? [el('span', { class: 'passive-mark', text: ' ○', 'aria-label': PASSIVE_TEXT })]
              : []),
          ),
          el('td', {}, type),
          el('td', {}, parent),
          ...cells,
          el(
            'td',
            { class: 'row-tools' },
            btn(
              `Move link ${i + 1} up`,
              '↑',
              () => {
                this.doc = moveLink(this.doc, i, -1);
                this.changed(true);
              },
              i === 0,
            ),
            btn(
              `Move link ${i + 1} down`,
              '↓',
              () => {
                this.doc = moveLink(this.doc, i, 1);
                this.changed(true);
              },
              i === d.links.length - 1,
            ),
            btn(
              `Remove link ${i + 1}`,
              '✕',
              () => {
                this.doc = removeLink(this.doc, i);
                this.changed(true);
              },
              d.links.length <= 1,
            ),
          ),
        ),
      );
    });
    const add = el('button', { type: 'button', text: '+ Add link' });
    add.addEventListener('click', () => {
      this.doc = addLink(this.doc);
      this.changed(true);
    });
    const table = el(
      'div',
      { class: 'table-wrap' },
      el(
        'table',
        { class: 'dh' },
        el('caption', {
          text:
            d.convention === 'urdf'
              ? 'Joints as URDF writes them (origin xyz and rpy from the previous link frame, axis in the link frame) and link inertial parameters (numbers or expressions: L1, pi/2, -90 deg, 0.5*m2)'
              : 'Denavit-Hartenberg table and link inertial parameters (numbers or expressions: L1, pi/2, -90 deg, 0.5*m2)',
        }),
        el('thead', {}, head),
        body,
      ),
    );
    this.root.replaceChildren(
      settings,
      table,
      scrollHint(table),
      add,
      el('pre', { class: 'form-errors err', role: 'status' }),
      el('pre', { class: 'form-warnings', role: 'status' }),
    );
    this.valuesKey = undefined;
    this.renderValues();
  }

  private renderValues(): void {
    const rows = valueRows(this.doc);
    const key = rows.map((r) => r.symbol).join(',');
    if (key === this.valuesKey) return;
    this.valuesKey = key;
    for (const p of [...this.inputs.keys()]) if (p.startsWith('values.')) this.inputs.delete(p);
    if (rows.length === 0) {
      this.valuesRoot.replaceChildren(
        el('p', { class: 'muted', text: 'The robot has no symbols: every parameter is a number.' }),
      );
      return;
    }
    const grid = el('div', { class: 'values-grid' });
    for (const r of rows) {
      const path = `values.${r.symbol}`;
      const id = `v-${r.symbol}`;
      const input = el('input', {
        id,
        type: 'number',
        step: 'any',
        class: 'cell',
        'aria-describedby': `${id}-err`,
      });
      input.value = r.value === undefined ? '' : String(r.value);
      input.dataset.path = path;
      if (r.value === undefined) input.classList.add('missing');
      input.addEventListener('input', () => {
        const x = input.valueAsNumber;
        if (input.value.trim() === '' || !Number.isFinite(x)) delete this.doc.values[r.symbol];
        else this.doc.values[r.symbol] = x;
        input.classList.toggle(
          'missing',
          !Object.prototype.hasOwnProperty.call(this.doc.values, r.symbol),
        );
        this.callbacks.onChange(cloneDoc(this.doc), false);
      });
      const err = el('span', { id: `${id}-err`, class: 'err', role: 'status' });
      this.inputs.set(path, input);
      this.errorSpans.set(path, err);
      grid.append(
        el('div', { class: 'value' }, el('label', { for: id, text: r.symbol }), input, err),
      );
    }
    this.valuesRoot.replaceChildren(
      el('p', {
        class: 'muted',
        text: 'Numbers for the symbols, used to evaluate and simulate (the equations stay symbolic).',
      }),
      grid,
    );
  }
}

/**
 * A visible cue under a table wider than its panel (scrollbars may be hidden, as overlay
 * scrollbars are): which columns are out of sight, as a button that scrolls to them.
 * Hidden while every column shows; kept current on scrolling and resizing.
 */
function scrollHint(wrap: HTMLElement): HTMLButtonElement {
  const hint = el('button', { type: 'button', class: 'small scroll-hint' });
  hint.hidden = true;
  let direction = 1;
  const update = () => {
    const box = wrap.getBoundingClientRect();
    const heads = [...wrap.querySelectorAll<HTMLElement>('thead th')];
    const name = (h: HTMLElement) => h.textContent ?? '';
    const right = heads.filter((h) => h.getBoundingClientRect().right > box.right + 1).map(name);
    const left = heads.filter((h) => h.getBoundingClientRect().left < box.left - 1).map(name);
    direction = right.length > 0 ? 1 : -1;
    hint.hidden = right.length === 0 && left.length === 0;
    hint.textContent =
      right.length > 0
        ? `More columns → ${right.join(', ')}`
        : left.length > 0
          ? `← More columns: ${left.join(', ')}`
          : '';
    hint.dataset.hidden = (right.length > 0 ? right : left).join(',');
  };
  hint.addEventListener('click', () =>
    wrap.scrollBy({ left: direction * wrap.clientWidth * 0.8, behavior: 'smooth' }),
  );
  wrap.addEventListener('scroll', update, { passive: true });
  if (typeof ResizeObserver !== 'undefined') new ResizeObserver(update).observe(wrap);
  requestAnimationFrame(update);
  return hint;
}

const PASSIVE_TEXT = 'a passive joint: no motor drives it, the loops move it';

/** A mimic joint's relation as the form's row says it: "follows joint 2: q = -1 q2 + 0.05". */
function mimicText(m: Record<string, unknown>): string {
  const j = typeof m.joint === 'number' ? `joint ${m.joint}` : `"${String(m.joint)}"`;
  const k = typeof m.multiplier === 'number' ? m.multiplier : 1;
  const o = typeof m.offset === 'number' ? m.offset : 0;
  return `a mimic joint: follows ${j}, q = ${k} · q_${typeof m.joint === 'number' ? m.joint : 'joint'}${o ? ` ${o < 0 ? '-' : '+'} ${Math.abs(o)}` : ''}`;
}

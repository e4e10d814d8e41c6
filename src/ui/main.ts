/**
 * The page: wires the robot editor, the derivation worker, the equations view and the URL.
 * Editing (debounced) or pressing Derive sends the robot to the worker; a new edit
 * supersedes a running derivation; Cancel stops it at once.
 */
import './style.css';
import type { Coordinates, Method } from '../dynamics/derive';
import {
  browserWorkerFactory,
  DerivationClient,
  DerivationError,
  type DeriveResult,
} from '../worker/client';
import { copyText, download, el } from './dom';
import { EquationsView } from './equations-view';
import { checkerFor } from './check-field';
import { DEFAULT_EXAMPLE, EXAMPLES } from './examples';
import { cellMarks, toJson, toRobotDoc, type RobotDoc } from './form-model';
import { FormView } from './form-view';
import { readLocation, writeLocation } from './url-state';
import { parseRobot } from '../robot/parse';
// (the URDF reader is in the page's bundle already: the in-page worker fallback writes the
// identified robot back into its file with it)
import { importUrdf, MAX_URDF_BYTES, urdfSource } from '../urdf/urdf-import';
import { identifiedUrdf } from '../urdf/urdf-writeback';
import { numericRobot } from '../numeric/numeric-robot';
import type { SimPanel } from './sim-panel';
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import type { ErrorData } from '../worker/protocol';
import type { RobotSource } from '../robot/types';
import { DEFAULT_SIZE_ADVICE } from '../cas/term-budget';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

/** The Significance control's value as the worker takes it. */
const significanceOf = (v: string): number | 'off' | 'auto' =>
  v === 'off' || v === 'auto' ? v : Number(v);

const STAGE_LABEL: Record<string, string> = {
  transforms: 'transforms T_0i',
  jacobians: 'partial derivatives',
  inertia: 'inertia matrix D',
  christoffel: 'Christoffel symbols / H',
  gravity: 'gravity G',
  equations: 'equations',
  simplification: 'simplification',
};

/**
 * The 3-D view and simulation follow the editor and the derivations. three.js is loaded
 * after the page is up (its own chunk), so it does not delay the form and the equations;
 * until then only the latest document and derivation are kept.
 */
function connectSimulation(host: HTMLElement) {
  let panel: SimPanel | undefined;
  let doc: RobotDoc | undefined;
  /** the latest equations to simulate, or why there are none */
  let dynamics: { spec: DynamicsSpec } | { why: string } | undefined;
  const apply = () => {
    if (!panel) return;
    if (doc) {
      const r = parseRobot(toJson(doc));
      if (r.ok) panel.setModel(r.robot);
      panel.setDynamics(undefined, 'the equations are being derived…');
      doc = undefined;
    }
    if (dynamics) {
      if ('spec' in dynamics) panel.setDynamics(dynamics.spec);
      else panel.setDynamics(undefined, dynamics.why);
      dynamics = undefined;
    }
  };
  host.textContent = 'Loading the 3-D view…';
  const load = () =>
    void import('./sim-panel')
      .then((m) => {
        panel = new m.SimPanel(host);
        apply();
      })
      .catch((e: unknown) => {
        host.textContent = `The 3-D view could not be loaded: ${(e as Error).message}`;
      });
  // after the form and the first equations have had the main thread
  if ('requestIdleCallback' in globalThis) requestIdleCallback(load, { timeout: 1500 });
  else setTimeout(load, 300);
  return {
    onDocChange(d: RobotDoc): void {
      doc = d;
      dynamics = undefined;
      apply();
    },
    onDerived(r: DeriveResult): void {
      dynamics = r.dynamics.ok ? { spec: r.dynamics.spec } : { why: r.dynamics.error.message };
      apply();
    },
    /** Equations to simulate without a derivation to show (the Newton-Euler recursion). */
    onSpec(spec: DynamicsSpec): void {
      dynamics = { spec };
      apply();
    },
    /** The derivation ended without equations to simulate. */
    onFailed(why: string): void {
      dynamics = { why };
      apply();
    },
  };
}

/** A panel that follows the derived robot: setRobot, or clear when the cells are invalid. */
interface RobotPanel {
  setRobot(robot: unknown, name: string): void;
  clear(message: string): void;
}

/**
 * A panel in its own chunk, loaded in idle time (the Code panel's highlight.js, the Identify
 * panel's solver), following the derived robot.
 */
function connectLazy(
  host: HTMLElement,
  what: string,
  invalid: string,
  make: (host: HTMLElement) => Promise<RobotPanel>,
) {
  let panel: RobotPanel | undefined;
  let latest: { robot: unknown; name: string } | undefined;
  const load = () =>
    void make(host)
      .then((p) => {
        panel = p;
        if (latest) panel.setRobot(latest.robot, latest.name);
      })
      .catch((e: unknown) => {
        host.textContent = `The ${what} panel could not be loaded: ${(e as Error).message}`;
      });
  if ('requestIdleCallback' in globalThis) requestIdleCallback(load, { timeout: 2000 });
  else setTimeout(load, 500);
  return {
    onDerived(robot: unknown, name: string): void {
      latest = { robot, name };
      panel?.setRobot(robot, name);
    },
    /** The form has invalid cells: nothing for a robot that is not there. */
    onInvalid(): void {
      latest = undefined;
      panel?.clear(invalid);
    },
  };
}

/** The page's controls and panels, found or made once; `form` once it exists. */
interface Page {
  readonly notice: HTMLDivElement;
  readonly errorBox: HTMLDivElement;
  readonly progress: HTMLProgressElement;
  readonly stage: HTMLSpanElement;
  readonly status: HTMLSpanElement;
  readonly cancelBtn: HTMLButtonElement;
  readonly methodSel: HTMLSelectElement;
  readonly coordinatesSel: HTMLSelectElement;
  readonly significanceSel: HTMLSelectElement;
  readonly exampleSel: HTMLSelectElement;
  readonly equations: EquationsView;
  readonly client: DerivationClient;
  readonly hooks: ReturnType<typeof connectSimulation>;
  readonly code: ReturnType<typeof connectLazy>;
  readonly steps: ReturnType<typeof connectLazy>;
  readonly identifyPanel: ReturnType<typeof connectLazy>;
  form?: FormView;
  /** the URDF the robot was imported from, while it is the page's robot */
  source?: RobotSource;
}

function pageParts(): Page {
  return {
    notice: $<HTMLDivElement>('notice'),
    errorBox: $<HTMLDivElement>('error'),
    progress: $<HTMLProgressElement>('progress'),
    stage: $<HTMLSpanElement>('stage'),
    status: $<HTMLSpanElement>('status'),
    cancelBtn: $<HTMLButtonElement>('cancel'),
    methodSel: $<HTMLSelectElement>('method'),
    coordinatesSel: $<HTMLSelectElement>('coordinates'),
    significanceSel: $<HTMLSelectElement>('significance'),
    exampleSel: $<HTMLSelectElement>('example'),
    equations: new EquationsView($('equations')),
    client: new DerivationClient(browserWorkerFactory()),
    hooks: connectSimulation($('view3d')),
    code: connectLazy($('code'), 'Code', 'Fix the invalid fields to generate code.', (h) =>
      import('./code-panel').then((m) => new m.CodePanel(h)),
    ),
    steps: connectLazy($('steps'), 'Steps', 'Fix the invalid fields to see the steps.', (h) =>
      import('./steps-panel').then((m) => new m.StepsPanel(h)),
    ),
    identifyPanel: connectLazy(
      $('identify'),
      'Identify',
      'Fix the invalid fields to find the base parameters.',
      (h) => import('./identify-panel').then((m) => new m.IdentifyPanel(h)),
    ),
  };
}

function formOf(p: Page): FormView {
  if (!p.form) throw new Error('the form is made before anything uses it');
  return p.form;
}

/** The robot a visit starts with: the link's, else the default example (and why). */
function openingDocument(p: Page): { doc: RobotDoc; fromLink: boolean } {
  const fromUrl = readLocation(location.hash);
  if (fromUrl?.ok) return { doc: toRobotDoc(fromUrl.doc), fromLink: true };
  if (fromUrl && !fromUrl.ok) {
    p.notice.textContent = `The link could not be opened: ${fromUrl.reason}. Showing the default robot instead.`;
    p.notice.hidden = false;
  }
  return { doc: toRobotDoc(DEFAULT_EXAMPLE.doc), fromLink: false };
}

/**
 * Derivation on demand: run now, or after a pause in typing; a newer run supersedes an
 * older one (`generation`), and cancel stops the worker.
 */
function deriver(p: Page): { run(): void; schedule(): void; cancel(): void } {
  let timer: ReturnType<typeof setTimeout> | undefined;
  let generation = 0;
  const setBusy = (busy: boolean) => {
    p.progress.hidden = !busy;
    p.cancelBtn.hidden = !busy;
    if (!busy) p.stage.textContent = '';
  };
  const failed = (gen: number, e: unknown) => {
    if (gen !== generation) return;
    setBusy(false);
    if (e instanceof DerivationError && e.data.code === 'cancelled') {
      p.status.textContent = 'Cancelled.';
      p.hooks.onFailed('the derivation was cancelled');
      return;
    }
    const data: Omit<ErrorData, 'name'> =
      e instanceof DerivationError ? e.data : { message: String(e), code: 'internal' };
    if (data.code === 'too-large') {
      // the robot is fine; its expanded equations are too large to build: say so where
      // the status goes, and offer what works for any robot
      p.equations.clear('The expanded equations are too large to show for this robot.');
      const { cause, remedy } = data.advice ?? DEFAULT_SIZE_ADVICE;
      p.status.textContent = `Stopped: ${data.message}. ${cause}; the Code panel below gives the Newton-Euler recursion (compact form) and code for any robot, or ${remedy}.`;
      document.body.dataset.stopped = String(gen);
      const spec = e instanceof DerivationError && e.dynamics?.ok ? e.dynamics.spec : undefined;
      if (spec) p.hooks.onSpec(spec);
      else p.hooks.onFailed('its expanded equations are too large to build (see the status line)');
      return;
    }
    // a closed chain (issue 33): no closed form yet, said where the equations go; its
    // simulation runs in its actuated joints on the loops' kernels
    const chainSpec = e instanceof DerivationError && e.dynamics?.ok ? e.dynamics.spec : undefined;
    if (chainSpec?.kind === 'closed-chain') {
      p.equations.clear(`This robot closes loops: ${data.message}.`);
      p.status.textContent = `A closed chain of ${chainSpec.n} actuated joints: it simulates with its loops closed at every step (below); dynagen eval and codegen give its equations in numbers and code.`;
      document.body.dataset.derived = String(gen);
      p.hooks.onSpec(chainSpec);
      return;
    }
    if (data.errors) formOf(p).showErrors(new Map(data.errors.map((x) => [x.path, x.message])));
    p.errorBox.textContent = `The derivation failed: ${data.message}`;
    p.errorBox.hidden = false;
    p.status.textContent = '';
    p.hooks.onFailed('the derivation failed (see above)');
  };
  const run = () => {
    clearTimeout(timer);
    const form = formOf(p);
    const doc = form.current;
    const { errors, warnings } = cellMarks(doc);
    form.showErrors(errors, warnings);
    if (errors.size > 0) {
      p.status.textContent = `${errors.size} invalid field${errors.size > 1 ? 's' : ''}: fix ${errors.size > 1 ? 'them' : 'it'} to derive.`;
      p.code.onInvalid();
      p.steps.onInvalid();
      p.identifyPanel.onInvalid();
      return;
    }
    const gen = ++generation;
    p.errorBox.hidden = true;
    setBusy(true);
    p.progress.value = 0;
    p.status.textContent = '';
    const t0 = performance.now();
    const robotJson = toJson(doc);
    // the code does not wait for the closed form: it comes from the recursion
    p.code.onDerived(robotJson, doc.name);
    p.steps.onDerived(robotJson, doc.name);
    // the Identify panel writes the identified robot back into the imported file, if any
    p.identifyPanel.onDerived(p.source ? { ...robotJson, source: p.source } : robotJson, doc.name);
    p.client
      .derive(
        robotJson,
        p.methodSel.value as Method,
        {
          onDynamics: (spec) => {
            if (gen === generation) p.hooks.onSpec(spec);
          },
          onProgress: (s, f) => {
            p.progress.value = f;
            p.stage.textContent = `${STAGE_LABEL[s] ?? s}…`;
          },
        },
        p.coordinatesSel.value as Coordinates,
        significanceOf(p.significanceSel.value),
      )
      .then((r) => {
        if (gen !== generation) return;
        setBusy(false);
        p.equations.show(r.report, checkerFor(robotJson));
        const total = performance.now() - t0;
        p.status.textContent = `${r.report.n} joints${r.report.floating ? ' on a floating base' : ''}, ${r.report.terms.toLocaleString('en')} terms; derived in ${r.timings.deriveMs.toFixed(0)} ms, simplified in ${r.timings.printMs.toFixed(0)} ms (${total.toFixed(0)} ms in all${p.client.usesWorker ? '' : ', in the page'})`;
        document.body.dataset.derived = String(gen);
        p.hooks.onDerived(r);
      })
      .catch((e: unknown) => failed(gen, e));
  };
  return {
    run,
    schedule: () => {
      clearTimeout(timer);
      timer = setTimeout(run, 500);
    },
    cancel: () => {
      generation++;
      p.client.cancel();
      setBusy(false);
      p.status.textContent = 'Cancelled.';
      p.hooks.onFailed('the derivation was cancelled');
    },
  };
}

/**
 * The one way a document becomes the page's robot: an example, a URDF (with its file as
 * `source`, kept beside the form and out of the address: URDF downloads write back into it),
 * a link.
 */
function loadDocument(p: Page, derive: () => void, doc?: RobotDoc, source?: RobotSource): void {
  const form = formOf(p);
  p.source = source;
  if (doc) form.load(doc);
  writeLocation(toJson(form.current));
  p.hooks.onDocChange(form.current);
  derive();
}

/**
 * The importer's notes, summarized: each note's subject with the number of things it lists
 * (`links merged rigidly into the joints' links (40)`), the notes whole behind a disclosure (a
 * 32-joint humanoid's would be a wall of names).
 */
function importNotes(notes: readonly string[]): (Node | string)[] {
  if (notes.length === 0) return [];
  const heads = notes.flatMap((note) => {
    // the whole tree is said in the line already
    if (note.startsWith('the whole tree')) return [];
    const at = note.indexOf(': ');
    if (at < 0) return [note];
    // a plain list (no parentheses) of names or readings: counted
    const tail = note.slice(at + 2);
    const items = /[()]/.test(tail) ? 0 : tail.split(/[;,] /).length;
    return [items >= 3 ? `${note.slice(0, at)} (${items})` : note.slice(0, at)];
  });
  const line = heads.join('; ');
  const list = el('ul', {}, ...notes.map((n) => el('li', { text: n })));
  const details = el(
    'details',
    { class: 'import-notes' },
    el('summary', { text: `the ${notes.length === 1 ? 'note' : `${notes.length} notes`} in full` }),
    list,
  );
  return [line ? ` ${line.charAt(0).toUpperCase()}${line.slice(1)}. ` : ' ', details];
}

/** URDF in (the button, or a file dropped on the editor) and out (the download button). */
function connectUrdf(p: Page, load: (doc: RobotDoc, source?: RobotSource) => void): void {
  /** A choice of the chain's tip link and its Import button. */
  const tipPicker = (tips: readonly string[]): (HTMLElement | Text)[] => {
    const pick = el('select', { id: 'urdf-tip', 'aria-label': 'Tip link of the chain' });
    for (const t of tips) pick.append(el('option', { value: t, text: t }));
    const go = el('button', {
      type: 'button',
      class: 'small',
      id: 'urdf-tip-import',
      text: 'Import',
    });
    go.addEventListener('click', () => void openUrdf(lastFile!, pick.value));
    return [pick, document.createTextNode(' '), go];
  };
  let lastFile: File | undefined;
  /** A URDF file, imported in the page: its robot loads like an example; notes show. */
  const openUrdf = async (file: File, tip?: string) => {
    lastFile = file;
    let result;
    let source: RobotSource | undefined;
    try {
      if (file.size > MAX_URDF_BYTES)
        throw new Error(`the file is larger than ${MAX_URDF_BYTES / 1024 / 1024} MB`);
      const text = await file.text();
      const floating = $<HTMLInputElement>('urdf-floating').checked;
      const options = {
        // a floating robot is imported whole (its tip choice is for a fixed chain)
        ...(tip && !floating ? { tip } : {}),
        snap: $<HTMLInputElement>('urdf-snap').checked,
        ...(floating ? { floating: true } : {}),
        ...($<HTMLInputElement>('urdf-mimic').checked ? {} : { mimic: false }),
      };
      result = importUrdf(text, options);
      source = urdfSource(text, options);
    } catch (e) {
      const tips = (e as { tips?: readonly string[] }).tips;
      const why = (e as Error).message.split(': choose one chain with --tip')[0];
      p.notice.replaceChildren(`${file.name}: ${why}`);
      // several chains and the tree cannot be taken whole: the user picks the tip link
      if (tips)
        p.notice.append(
          `. Import one of its ${tips.length} chains, ending at `,
          ...tipPicker(tips),
        );
      p.notice.hidden = false;
      return;
    }
    const joints = result.doc.links ? (result.doc.links as unknown[]).length : 0;
    const floats = result.doc.base === 'floating';
    p.notice.replaceChildren(
      `Imported ${file.name}: ${joints} joints${floats ? ' on a floating base' : result.tips ? ' (the whole tree)' : ''}.`,
      ...importNotes(result.notes),
    );
    // a tree imported whole: one of its chains is a click away
    if (result.tips && !floats)
      p.notice.append(' Or import only the chain ending at ', ...tipPicker(result.tips));
    p.notice.hidden = false;
    p.exampleSel.value = '';
    load(toRobotDoc(result.doc), source);
  };
  const fileInput = $<HTMLInputElement>('urdf-file');
  $('open-urdf').addEventListener('click', () => fileInput.click());
  fileInput.addEventListener('change', () => {
    const f = fileInput.files?.[0];
    fileInput.value = '';
    if (f) void openUrdf(f);
  });
  const editor = document.querySelector<HTMLElement>('section.editor')!;
  editor.addEventListener('dragover', (e) => {
    e.preventDefault();
    editor.classList.add('dropping');
  });
  editor.addEventListener('dragleave', () => editor.classList.remove('dropping'));
  editor.addEventListener('drop', (e) => {
    e.preventDefault();
    editor.classList.remove('dropping');
    const f = e.dataTransfer?.files?.[0];
    if (f) void openUrdf(f);
  });
  $('download-urdf').addEventListener('click', () => {
    const current = formOf(p).current;
    const parsed = parseRobot({ ...toJson(current), ...(p.source ? { source: p.source } : {}) });
    if (!parsed.ok) {
      p.status.textContent = 'Fix the invalid fields to download a URDF.';
      return;
    }
    try {
      const name = (current.name || 'robot').replace(/[^A-Za-z0-9]+/g, '-').toLowerCase();
      // an imported robot: its own file, with the form's bodies written into it
      const written = identifiedUrdf(parsed.robot, numericRobot(parsed.robot));
      if (written.note) p.status.textContent = `URDF: ${written.note}.`;
      download(`${name.slice(0, 60) || 'robot'}.urdf`, written.urdf, 'application/xml');
    } catch (e) {
      p.status.textContent = `Cannot export: ${(e as Error).message}`;
    }
  });
}

function start(): void {
  const p = pageParts();
  const opening = openingDocument(p);
  for (const ex of EXAMPLES) {
    const o = document.createElement('option');
    o.value = ex.id;
    o.textContent = ex.label;
    p.exampleSel.append(o);
  }
  p.exampleSel.value = opening.fromLink ? '' : DEFAULT_EXAMPLE.id;

  const derive = deriver(p);
  const form = new FormView($('form'), $('values'), opening.doc, {
    onChange: (doc) => {
      const marks = cellMarks(doc);
      form.showErrors(marks.errors, marks.warnings);
      writeLocation(toJson(doc));
      p.hooks.onDocChange(doc);
      derive.schedule();
    },
  });
  p.form = form;
  const load = (doc: RobotDoc, source?: RobotSource) => loadDocument(p, derive.run, doc, source);

  p.exampleSel.addEventListener('change', () => {
    const ex = EXAMPLES.find((e) => e.id === p.exampleSel.value);
    if (!ex) return;
    p.notice.hidden = true;
    load(toRobotDoc(ex.doc));
  });
  for (const control of [p.methodSel, p.coordinatesSel, p.significanceSel])
    control.addEventListener('change', derive.run);
  $('derive').addEventListener('click', derive.run);
  p.cancelBtn.addEventListener('click', derive.cancel);
  connectUrdf(p, load);
  $('share').addEventListener('click', () => {
    const url = writeLocation(toJson(form.current));
    void copyText(url).then((ok) => {
      p.status.textContent = ok ? 'Link copied.' : `Link: ${url}`;
    });
  });

  p.equations.clear('Deriving…');
  // a link's robot is already in the address bar
  if (opening.fromLink) {
    p.hooks.onDocChange(form.current);
    derive.run();
  } else loadDocument(p, derive.run);
  document.body.dataset.ready = 'true';
  document.body.dataset.readyAt = String(Math.round(performance.now()));
}

start();

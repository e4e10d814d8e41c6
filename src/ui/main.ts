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
import { DEFAULT_EXAMPLE, EXAMPLES } from './examples';
import { cellMarks, toJson, toRobotDoc, type RobotDoc } from './form-model';
import { FormView } from './form-view';
import { readLocation, writeLocation } from './url-state';
import { parseRobot } from '../robot/parse';
import type { SimPanel } from './sim-panel';
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import type { ErrorData } from '../worker/protocol';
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

function start(): void {
  const notice = $<HTMLDivElement>('notice');
  const errorBox = $<HTMLDivElement>('error');
  const progress = $<HTMLProgressElement>('progress');
  const stage = $<HTMLSpanElement>('stage');
  const status = $<HTMLSpanElement>('status');
  const cancelBtn = $<HTMLButtonElement>('cancel');
  const methodSel = $<HTMLSelectElement>('method');
  const coordinatesSel = $<HTMLSelectElement>('coordinates');
  const significanceSel = $<HTMLSelectElement>('significance');
  const exampleSel = $<HTMLSelectElement>('example');
  const equations = new EquationsView($('equations'));
  const client = new DerivationClient(browserWorkerFactory());
  const hooks = connectSimulation($('view3d'));
  const code = connectLazy($('code'), 'Code', 'Fix the invalid fields to generate code.', (h) =>
    import('./code-panel').then((m) => new m.CodePanel(h)),
  );
  const identifyPanel = connectLazy(
    $('identify'),
    'Identify',
    'Fix the invalid fields to find the base parameters.',
    (h) => import('./identify-panel').then((m) => new m.IdentifyPanel(h)),
  );

  let initial: RobotDoc = toRobotDoc(DEFAULT_EXAMPLE.doc);
  const fromUrl = readLocation(location.hash);
  if (fromUrl?.ok) initial = toRobotDoc(fromUrl.doc);
  else if (fromUrl && !fromUrl.ok) {
    notice.textContent = `The link could not be opened: ${fromUrl.reason}. Showing the default robot instead.`;
    notice.hidden = false;
  }

  for (const ex of EXAMPLES) {
    const o = document.createElement('option');
    o.value = ex.id;
    o.textContent = ex.label;
    exampleSel.append(o);
  }
  exampleSel.value = fromUrl?.ok ? '' : DEFAULT_EXAMPLE.id;

  let timer: ReturnType<typeof setTimeout> | undefined;
  let generation = 0;

  const setBusy = (busy: boolean) => {
    progress.hidden = !busy;
    cancelBtn.hidden = !busy;
    if (!busy) stage.textContent = '';
  };

  const runDerive = () => {
    clearTimeout(timer);
    const doc = form.current;
    const { errors, warnings } = cellMarks(doc);
    form.showErrors(errors, warnings);
    if (errors.size > 0) {
      status.textContent = `${errors.size} invalid field${errors.size > 1 ? 's' : ''}: fix ${errors.size > 1 ? 'them' : 'it'} to derive.`;
      code.onInvalid();
      identifyPanel.onInvalid();
      return;
    }
    const gen = ++generation;
    errorBox.hidden = true;
    setBusy(true);
    progress.value = 0;
    status.textContent = '';
    const t0 = performance.now();
    const robotJson = toJson(doc);
    // the code does not wait for the closed form: it comes from the recursion
    code.onDerived(robotJson, doc.name);
    identifyPanel.onDerived(robotJson, doc.name);
    client
      .derive(
        robotJson,
        methodSel.value as Method,
        {
          onDynamics: (spec) => {
            if (gen === generation) hooks.onSpec(spec);
          },
          onProgress: (s, f) => {
            progress.value = f;
            stage.textContent = `${STAGE_LABEL[s] ?? s}…`;
          },
        },
        coordinatesSel.value as Coordinates,
        significanceOf(significanceSel.value),
      )
      .then((r) => {
        if (gen !== generation) return;
        setBusy(false);
        equations.show(r.report);
        const total = performance.now() - t0;
        status.textContent = `${r.report.n} joints, ${r.report.terms.toLocaleString('en')} terms; derived in ${r.timings.deriveMs.toFixed(0)} ms, simplified in ${r.timings.printMs.toFixed(0)} ms (${total.toFixed(0)} ms in all${client.usesWorker ? '' : ', in the page'})`;
        document.body.dataset.derived = String(gen);
        hooks.onDerived(r);
      })
      .catch((e: unknown) => {
        if (gen !== generation) return;
        setBusy(false);
        if (e instanceof DerivationError && e.data.code === 'cancelled') {
          status.textContent = 'Cancelled.';
          hooks.onFailed('the derivation was cancelled');
          return;
        }
        const data: Omit<ErrorData, 'name'> =
          e instanceof DerivationError ? e.data : { message: String(e), code: 'internal' };
        if (data.code === 'too-large') {
          // the robot is fine; its expanded equations are too large to build: say so where
          // the status goes, and offer what works for any robot
          equations.clear('The expanded equations are too large to show for this robot.');
          const { cause, remedy } = data.advice ?? DEFAULT_SIZE_ADVICE;
          status.textContent = `Stopped: ${data.message}. ${cause}; the Code panel below gives the Newton-Euler recursion (compact form) and code for any robot, or ${remedy}.`;
          document.body.dataset.stopped = String(gen);
          const spec = e instanceof DerivationError && e.dynamics?.ok ? e.dynamics.spec : undefined;
          if (spec) hooks.onSpec(spec);
          else
            hooks.onFailed('its expanded equations are too large to build (see the status line)');
          return;
        }
        if (data.errors) form.showErrors(new Map(data.errors.map((x) => [x.path, x.message])));
        errorBox.textContent = `The derivation failed: ${data.message}`;
        errorBox.hidden = false;
        status.textContent = '';
        hooks.onFailed('the derivation failed (see above)');
      });
  };

  const form = new FormView($('form'), $('values'), initial, {
    onChange: (doc) => {
      const marks = cellMarks(doc);
      form.showErrors(marks.errors, marks.warnings);
      writeLocation(toJson(doc));
      hooks.onDocChange(doc);
      clearTimeout(timer);
      timer = setTimeout(runDerive, 500);
    },
  });

  exampleSel.addEventListener('change', () => {
    const ex = EXAMPLES.find((e) => e.id === exampleSel.value);
    if (!ex) return;
    notice.hidden = true;
    form.load(toRobotDoc(ex.doc));
    writeLocation(toJson(form.current));
    hooks.onDocChange(form.current);
    runDerive();
  });
  methodSel.addEventListener('change', runDerive);
  coordinatesSel.addEventListener('change', runDerive);
  significanceSel.addEventListener('change', runDerive);
  $('derive').addEventListener('click', runDerive);
  cancelBtn.addEventListener('click', () => {
    generation++;
    client.cancel();
    setBusy(false);
    status.textContent = 'Cancelled.';
    hooks.onFailed('the derivation was cancelled');
  });
  /** A URDF file, imported in the page: its robot loads like an example; notes show. */
  const openUrdf = async (file: File, tip?: string) => {
    const { importUrdf, MAX_URDF_BYTES } = await import('../urdf/urdf-import');
    let result;
    try {
      if (file.size > MAX_URDF_BYTES)
        throw new Error(`the file is larger than ${MAX_URDF_BYTES / 1024 / 1024} MB`);
      result = importUrdf(await file.text(), {
        ...(tip ? { tip } : {}),
        snap: $<HTMLInputElement>('urdf-snap').checked,
      });
    } catch (e) {
      const tips = (e as { tips?: readonly string[] }).tips;
      if (tips) {
        // several chains: the user picks the tip link
        const pick = el('select', { id: 'urdf-tip', 'aria-label': 'Tip link of the chain' });
        for (const t of tips) pick.append(el('option', { value: t, text: t }));
        const go = el('button', {
          type: 'button',
          class: 'small',
          id: 'urdf-tip-import',
          text: 'Import',
        });
        go.addEventListener('click', () => void openUrdf(file, pick.value));
        notice.replaceChildren(
          `${file.name} has ${tips.length} chains: import the one ending at `,
          pick,
          ' ',
          go,
        );
      } else notice.textContent = `${file.name}: ${(e as Error).message}`;
      notice.hidden = false;
      return;
    }
    notice.textContent = `Imported ${file.name}: ${result.doc.links ? (result.doc.links as unknown[]).length : 0} joints.${result.notes.length > 0 ? ` ${result.notes.join('; ')}.` : ''}`;
    notice.hidden = false;
    exampleSel.value = '';
    form.load(toRobotDoc(result.doc));
    writeLocation(toJson(form.current));
    hooks.onDocChange(form.current);
    runDerive();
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
    void import('../urdf/urdf-export').then(({ exportUrdf }) => {
      const parsed = parseRobot(toJson(form.current));
      if (!parsed.ok) {
        status.textContent = 'Fix the invalid fields to download a URDF.';
        return;
      }
      try {
        const name = (form.current.name || 'robot').replace(/[^A-Za-z0-9]+/g, '-').toLowerCase();
        download(
          `${name.slice(0, 60) || 'robot'}.urdf`,
          exportUrdf(parsed.robot),
          'application/xml',
        );
      } catch (e) {
        status.textContent = `Cannot export: ${(e as Error).message}`;
      }
    });
  });
  $('share').addEventListener('click', () => {
    const url = writeLocation(toJson(form.current));
    void copyText(url).then((ok) => {
      status.textContent = ok ? 'Link copied.' : `Link: ${url}`;
    });
  });

  equations.clear('Deriving…');
  if (!fromUrl?.ok) writeLocation(toJson(form.current));
  hooks.onDocChange(form.current);
  runDerive();
  document.body.dataset.ready = 'true';
  document.body.dataset.readyAt = String(Math.round(performance.now()));
}

start();

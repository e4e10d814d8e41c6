/**
 * The arm in three.js: base, a link body along each link's common normal and offset, joint
 * bodies (cylinder for R, box for P) on the joint axes, the end effector, optional frame
 * triads with labels and centre-of-mass markers; orbit, pan and zoom. Objects are made once
 * per robot and only moved afterwards; a frame is drawn only when something changed.
 * The one place three.js is imported.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import type { NumericRobot } from '../numeric/numeric-robot';
import { armPose, armScale, type ArmPose } from './kinematics';

const scratchA = new THREE.Vector3();
const scratchB = new THREE.Vector3();
const scratchDir = new THREE.Vector3();
const UP = new THREE.Vector3(0, 1, 0);
const scratchM = new THREE.Matrix4();

export class ArmScene {
  readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera: THREE.PerspectiveCamera;
  private readonly controls: OrbitControls;
  private readonly armGroup = new THREE.Group();
  private segments: THREE.Mesh[] = [];
  private jointMeshes: THREE.Mesh[] = [];
  private comMarkers: THREE.Mesh[] = [];
  private triads: THREE.Group[] = [];
  private effector: THREE.Mesh | undefined;
  /** a closed chain's cut joints (issue 33): a ball at frame A, a rod to frame B */
  private loopMarkers: { ball: THREE.Mesh; rod: THREE.Mesh }[] = [];
  /** a robot's contact forces (issue 33): an arrow per contact, m·g drawn as the robot's size */
  private contactArrows: THREE.ArrowHelper[] = [];
  private robotSize = 1;
  private weight = 1;
  private markerRadius = 0.01;
  /** a floating base's body (a box of its inertia) and where the view last followed it */
  private baseBox: { mesh: THREE.Mesh; com: readonly number[] } | undefined;
  private followed: [number, number, number] | undefined;
  /** the chosen frame (issue 31): its axes, the handle the pointer drags, the ellipsoid */
  private readonly chosen = new THREE.Group();
  private readonly chosenAxes = new THREE.AxesHelper(1);
  private readonly handle = new THREE.Mesh(
    new THREE.SphereGeometry(1, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0xf1c40f, transparent: true, opacity: 0.85 }),
  );
  private readonly ellipsoid = new THREE.Mesh(
    new THREE.SphereGeometry(1, 24, 16),
    new THREE.MeshBasicMaterial({
      color: 0x16a085,
      transparent: true,
      opacity: 0.25,
      depthWrite: false,
    }),
  );
  private readonly raycaster = new THREE.Raycaster();
  private robot: NumericRobot | undefined;
  private dirty = true;
  showFrames = true;
  showComs = true;

  constructor(private readonly host: HTMLElement) {
    // Multisampling is what a software renderer (SwiftShader, headless) can least afford.
    // and on such a renderer the canvas is drawn at a lower resolution (scaled up by CSS),
    // so that the page keeps its frame rate while the simulation runs.
    this.renderer = new THREE.WebGLRenderer({ antialias: !this.software });
    this.renderer.setPixelRatio(
      this.software ? 0.6 : Math.min(2, globalThis.devicePixelRatio || 1),
    );
    this.renderer.setClearColor(0xf4f6f9);
    host.append(this.renderer.domElement);
    this.renderer.domElement.setAttribute(
      'aria-label',
      '3-D view of the arm: drag to orbit, right-drag to pan, wheel to zoom',
    );
    this.renderer.domElement.tabIndex = 0;
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1); // DH base frames have z up
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => (this.dirty = true));
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(2, -3, 4);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(4, 20, 0xb8c0cc, 0xd8dde4);
    grid.rotation.x = Math.PI / 2;
    this.chosen.add(this.chosenAxes, this.handle);
    this.chosen.visible = false;
    this.ellipsoid.visible = false;
    this.scene.add(grid, this.armGroup, this.chosen, this.ellipsoid);
    new ResizeObserver(() => this.resize()).observe(host);
    this.resize();
  }

  private resize(): void {
    const w = Math.max(100, this.host.clientWidth);
    const h = Math.max(100, this.host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  private readonly software = softwareRenderer();

  /** Physically based shading on a GPU; cheap Lambert shading on a software renderer. */
  private material(p: { color: number; metalness?: number; roughness?: number }): THREE.Material {
    return this.software
      ? new THREE.MeshLambertMaterial({ color: p.color })
      : new THREE.MeshStandardMaterial(p);
  }

  /** Rebuilds the arm's objects for a robot (after an edit of the DH table). */
  setRobot(robot: NumericRobot): void {
    this.robot = robot;
    for (const o of [...this.armGroup.children]) {
      this.armGroup.remove(o);
      o.traverse((x) => {
        if (x instanceof THREE.Mesh) {
          x.geometry.dispose();
          (x.material as THREE.Material).dispose();
        }
      });
    }
    const s = armScale(robot);
    const r = Math.max(0.008, s * 0.025);
    const linkMat = this.material({
      color: 0x4a78b5,
      metalness: 0.2,
      roughness: 0.5,
    });
    const jointMatR = this.material({ color: 0xe07a2e, roughness: 0.4 });
    const jointMatP = this.material({ color: 0x2e9e6b, roughness: 0.4 });
    const cyl = new THREE.CylinderGeometry(r, r, 1, 16);
    this.segments = robot.links.flatMap(() => [
      new THREE.Mesh(cyl, linkMat),
      new THREE.Mesh(cyl, linkMat),
    ]);
    this.jointMeshes = robot.links.map((l) =>
      l.type === 'R'
        ? new THREE.Mesh(new THREE.CylinderGeometry(r * 1.8, r * 1.8, r * 5, 20), jointMatR)
        : new THREE.Mesh(new THREE.BoxGeometry(r * 3, r * 6, r * 3), jointMatP),
    );
    this.comMarkers = robot.links.map(
      () =>
        new THREE.Mesh(
          new THREE.SphereGeometry(r * 1.2, 12, 8),
          this.material({ color: 0xc0392b }),
        ),
    );
    this.triads = robot.links.map((_, i) => triad(s * 0.12, `${i + 1}`));
    this.triads.unshift(triad(s * 0.12, '0'));
    const base = new THREE.Mesh(
      new THREE.CylinderGeometry(r * 4, r * 5, r * 2, 24),
      this.material({ color: 0x555f6b }),
    );
    base.rotation.x = Math.PI / 2;
    base.position.z = -r;
    this.baseBox = undefined;
    this.followed = undefined;
    const b = robot.floating;
    if (b) {
      // a floating base: a box of its mass and inertia (sides from its principal moments),
      // moving with frame 0
      const I = b.inertiaCom;
      const side = (a: number, c: number, e: number) =>
        Math.sqrt(Math.max((6 * (I[c]![c]! + I[e]![e]! - I[a]![a]!)) / Math.max(b.mass, 1e-9), 0));
      const dims = [side(0, 1, 2), side(1, 0, 2), side(2, 0, 1)].map((x) =>
        Math.min(Math.max(x, r * 4), s),
      );
      // translucent: a real base's box hides the arm's joints behind it
      const material = this.material({ color: 0x6b7785, roughness: 0.6 });
      material.transparent = true;
      material.opacity = 0.35;
      material.depthWrite = false;
      const box = new THREE.Mesh(new THREE.BoxGeometry(dims[0]!, dims[1]!, dims[2]!), material);
      box.matrixAutoUpdate = false;
      base.visible = false;
      this.baseBox = { mesh: box, com: b.com };
      this.armGroup.add(box);
    }
    this.effector = new THREE.Mesh(
      new THREE.SphereGeometry(r * 1.6, 16, 12),
      this.material({ color: 0x8e44ad }),
    );
    this.loopMarkers = [];
    this.contactArrows = [];
    this.markerRadius = r;
    this.robotSize = s;
    const mass = robot.links.reduce((m, l) => m + l.mass, robot.floating?.mass ?? 0);
    this.weight = Math.max(1e-9, mass * Math.hypot(...robot.gravity));
    this.armGroup.add(
      base,
      ...this.segments,
      ...this.jointMeshes,
      ...this.comMarkers,
      ...this.triads,
      this.effector,
    );
    this.chosenAxes.scale.setScalar(s * 0.18);
    this.handle.scale.setScalar(r * 2.6);
    this.camera.position.set(s * 0.9, -s * 1.25, s * 0.8);
    this.controls.target.set(0, 0, s * 0.25);
    this.controls.update();
    this.dirty = true;
  }

  /** Poses the arm; returns the pose (frames, bodies) it drew. */
  setJoints(q: ArrayLike<number>): ArmPose | undefined {
    if (!this.robot) return undefined;
    const pose = armPose(this.robot, q);
    pose.bodies.forEach((b, i) => {
      place(this.segments[2 * i]!, b[0], b[1]);
      place(this.segments[2 * i + 1]!, b[1], b[2]);
    });
    pose.joints.forEach((j, i) => {
      const m = this.jointMeshes[i]!;
      m.position.set(...j.point);
      m.quaternion.setFromUnitVectors(UP, scratchDir.set(...j.axis).normalize());
    });
    pose.coms.forEach((c, i) => {
      this.comMarkers[i]!.position.set(...c);
      this.comMarkers[i]!.visible = this.showComs;
    });
    pose.frames.forEach((T, i) => {
      const t = this.triads[i]!;
      t.matrixAutoUpdate = false;
      t.matrix.set(
        T[0]!,
        T[1]!,
        T[2]!,
        T[3]!,
        T[4]!,
        T[5]!,
        T[6]!,
        T[7]!,
        T[8]!,
        T[9]!,
        T[10]!,
        T[11]!,
        0,
        0,
        0,
        1,
      );
      t.visible = this.showFrames;
    });
    const last = pose.frames[pose.frames.length - 1]!;
    this.effector?.position.set(last[3]!, last[7]!, last[11]!);
    if (this.baseBox) this.placeBase(pose.frames[0]!);
    this.dirty = true;
    return pose;
  }

  /**
   * A closed chain's loops (issue 33): each cut joint as a ball at its frame A and, where the
   * loop is open by more than round-off, a rod on to its frame B (base coordinates).
   */
  setLoops(cuts: readonly (readonly [readonly number[], readonly number[]])[]): void {
    while (this.loopMarkers.length < cuts.length) {
      const mat = this.material({ color: 0x27ae60, roughness: 0.4 });
      const ball = new THREE.Mesh(new THREE.SphereGeometry(this.markerRadius * 1.5, 12, 8), mat);
      const rod = new THREE.Mesh(
        new THREE.CylinderGeometry(this.markerRadius * 0.4, this.markerRadius * 0.4, 1, 8),
        mat,
      );
      this.armGroup.add(ball, rod);
      this.loopMarkers.push({ ball, rod });
    }
    this.loopMarkers.forEach((m, k) => {
      const cut = cuts[k];
      m.ball.visible = cut !== undefined;
      m.rod.visible = false;
      if (!cut) return;
      m.ball.position.set(cut[0][0]!, cut[0][1]!, cut[0][2]!);
      place(m.rod, cut[0], cut[1]);
    });
    this.dirty = true;
  }

  /** Contact forces as arrows at their points (base coordinates); the robot's weight is its size. */
  setContactForces(list: readonly { at: readonly number[]; force: readonly number[] }[]): void {
    while (this.contactArrows.length < list.length) {
      const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1, 0xc0392b);
      this.armGroup.add(a);
      this.contactArrows.push(a);
    }
    this.contactArrows.forEach((a, k) => {
      const c = list[k];
      const size = c ? Math.hypot(c.force[0]!, c.force[1]!, c.force[2]!) : 0;
      a.visible = size > 1e-9 * this.weight;
      if (!c || !a.visible) return;
      const len = (size / this.weight) * this.robotSize;
      a.position.set(c.at[0]!, c.at[1]!, c.at[2]!);
      a.setDirection(scratchDir.set(c.force[0]!, c.force[1]!, c.force[2]!).normalize());
      a.setLength(len, Math.min(len * 0.3, this.markerRadius * 4), this.markerRadius * 2);
    });
    this.dirty = true;
  }

  /** A floating base's box at frame 0's pose; the camera follows the base as it moves. */
  private placeBase(T: ArrayLike<number>): void {
    const { mesh, com } = this.baseBox!;
    const c = [0, 1, 2].map(
      (r) =>
        T[4 * r]! * com[0]! + T[4 * r + 1]! * com[1]! + T[4 * r + 2]! * com[2]! + T[4 * r + 3]!,
    );
    mesh.matrix.set(
      T[0]!,
      T[1]!,
      T[2]!,
      c[0]!,
      T[4]!,
      T[5]!,
      T[6]!,
      c[1]!,
      T[8]!,
      T[9]!,
      T[10]!,
      c[2]!,
      0,
      0,
      0,
      1,
    );
    const p: [number, number, number] = [T[3]!, T[7]!, T[11]!];
    if (this.followed) {
      const d = new THREE.Vector3(
        p[0] - this.followed[0],
        p[1] - this.followed[1],
        p[2] - this.followed[2],
      );
      this.camera.position.add(d);
      this.controls.target.add(d);
      this.controls.update();
    }
    this.followed = p;
  }

  /**
   * The chosen frame at pose ⁰T_F (R row-major, pos), with its velocity manipulability
   * ellipsoid (semi-axes `radii` along `axes`, scaled by `scale`); undefined hides them.
   */
  setChosenFrame(
    frame:
      | {
          readonly R: ArrayLike<number>;
          readonly pos: ArrayLike<number>;
          readonly ellipsoid?: {
            readonly radii: readonly number[];
            readonly axes: readonly (readonly number[])[];
            readonly scale: number;
          };
        }
      | undefined,
  ): void {
    this.chosen.visible = frame !== undefined;
    this.ellipsoid.visible = frame?.ellipsoid !== undefined;
    this.dirty = true;
    if (!frame) return;
    const { R, pos } = frame;
    this.chosen.position.set(pos[0]!, pos[1]!, pos[2]!);
    this.chosen.quaternion.setFromRotationMatrix(
      scratchM.set(
        R[0]!,
        R[1]!,
        R[2]!,
        0,
        R[3]!,
        R[4]!,
        R[5]!,
        0,
        R[6]!,
        R[7]!,
        R[8]!,
        0,
        0,
        0,
        0,
        1,
      ),
    );
    const e = frame.ellipsoid;
    if (!e) return;
    const [a, b] = e.axes as [readonly number[], readonly number[]];
    // columns: the axes, a right-handed basis (the third, ± the eigenvector, is a × b)
    const z = [
      a[1]! * b[2]! - a[2]! * b[1]!,
      a[2]! * b[0]! - a[0]! * b[2]!,
      a[0]! * b[1]! - a[1]! * b[0]!,
    ];
    scratchM.set(
      a[0]!,
      b[0]!,
      z[0]!,
      0,
      a[1]!,
      b[1]!,
      z[1]!,
      0,
      a[2]!,
      b[2]!,
      z[2]!,
      0,
      0,
      0,
      0,
      1,
    );
    this.ellipsoid.position.copy(this.chosen.position);
    this.ellipsoid.quaternion.setFromRotationMatrix(scratchM);
    // a flat ellipsoid (a singular direction) keeps a sliver of thickness to be seen
    const floor = 1e-3 * e.scale * Math.max(...e.radii);
    this.ellipsoid.scale.set(
      Math.max(floor, e.scale * e.radii[0]!),
      Math.max(floor, e.scale * e.radii[1]!),
      Math.max(floor, e.scale * e.radii[2]!),
    );
  }

  /** The ray through a point of the canvas (client pixels). */
  private rayAt(clientX: number, clientY: number): THREE.Raycaster {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.camera);
    return this.raycaster;
  }

  /** What the pointer is on: the chosen frame's handle, a link (0-based), or nothing. */
  pick(clientX: number, clientY: number): 'handle' | number | undefined {
    const ray = this.rayAt(clientX, clientY);
    if (this.chosen.visible && ray.intersectObject(this.handle, false).length > 0) return 'handle';
    const hit = ray.intersectObjects([...this.segments, ...this.jointMeshes], false)[0];
    if (!hit) return undefined;
    const s = this.segments.indexOf(hit.object as THREE.Mesh);
    return s >= 0 ? Math.floor(s / 2) : this.jointMeshes.indexOf(hit.object as THREE.Mesh);
  }

  /**
   * Where the pointer's ray meets the plane through `point` facing the camera: the target of
   * a drag that keeps the frame at its depth in the view.
   */
  dragPoint(
    clientX: number,
    clientY: number,
    point: readonly number[],
  ): [number, number, number] | undefined {
    const ray = this.rayAt(clientX, clientY).ray;
    const normal = this.camera.getWorldDirection(scratchA.clone());
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(
      normal,
      scratchB.set(point[0]!, point[1]!, point[2]!),
    );
    const at = ray.intersectPlane(plane, new THREE.Vector3());
    return at ? [at.x, at.y, at.z] : undefined;
  }

  /** The canvas point (client pixels) a base-frame point is drawn at. */
  screenPoint(p: readonly number[]): [number, number] {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const v = new THREE.Vector3(p[0]!, p[1]!, p[2]!).project(this.camera);
    return [rect.left + ((v.x + 1) / 2) * rect.width, rect.top + ((1 - v.y) / 2) * rect.height];
  }

  /** Orbiting on or off (off while the frame is dragged). */
  set orbit(on: boolean) {
    this.controls.enabled = on;
  }

  /** Draws if anything changed since the last frame. */
  render(): boolean {
    if (!this.dirty) return false;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    return true;
  }

  invalidate(): void {
    this.dirty = true;
  }
}

function place(mesh: THREE.Mesh, a: readonly number[], b: readonly number[]): void {
  scratchA.set(a[0]!, a[1]!, a[2]!);
  scratchB.set(b[0]!, b[1]!, b[2]!);
  const len = scratchA.distanceTo(scratchB);
  mesh.visible = len > 1e-9;
  if (!mesh.visible) return;
  mesh.position.copy(scratchA).add(scratchB).multiplyScalar(0.5);
  mesh.scale.set(1, len, 1);
  mesh.quaternion.setFromUnitVectors(UP, scratchDir.copy(scratchB).sub(scratchA).normalize());
}

function triad(size: number, label: string): THREE.Group {
  const g = new THREE.Group();
  g.add(new THREE.AxesHelper(size));
  const canvas = document.createElement('canvas');
  canvas.width = 64;
  canvas.height = 32;
  const ctx = canvas.getContext('2d');
  if (ctx) {
    ctx.font = 'bold 22px sans-serif';
    ctx.fillStyle = '#1b1f24';
    ctx.fillText(`{${label}}`, 4, 24);
  }
  const sprite = new THREE.Sprite(
    new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }),
  );
  sprite.scale.set(size * 0.8, size * 0.4, 1);
  sprite.position.set(size * 0.3, size * 0.3, size * 0.3);
  g.add(sprite);
  return g;
}

/** True when WebGL runs on a CPU rasterizer (SwiftShader, llvmpipe). */
export function softwareRenderer(): boolean {
  try {
    const gl = document.createElement('canvas').getContext('webgl');
    const info = gl?.getExtension('WEBGL_debug_renderer_info');
    const name = info && gl ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
    return /swiftshader|llvmpipe|software/i.test(name);
  } catch {
    return false;
  }
}

export function webglAvailable(): boolean {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') ?? c.getContext('webgl'));
  } catch {
    return false;
  }
}

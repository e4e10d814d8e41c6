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
    this.scene.add(grid, this.armGroup);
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
    this.effector = new THREE.Mesh(
      new THREE.SphereGeometry(r * 1.6, 16, 12),
      this.material({ color: 0x8e44ad }),
    );
    this.armGroup.add(
      base,
      ...this.segments,
      ...this.jointMeshes,
      ...this.comMarkers,
      ...this.triads,
      this.effector,
    );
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
    this.dirty = true;
    return pose;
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

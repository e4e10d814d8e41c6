/** The example robots of examples/, bundled into the page, in menu order. */
const files = import.meta.glob('../../examples/*.json', {
  eager: true,
  import: 'default',
}) as Record<string, Record<string, unknown>>;

const ORDER = [
  'stanford-1988',
  'planar-2r',
  'planar-3r',
  'scara',
  'cylindrical',
  'stanford6-symbolic',
  'puma560',
  'puma560-symbolic',
  'panda7-symbolic',
  'ur5',
  'ur5-urdf-joints',
  'panda',
  'two-branch',
  'satellite-arm',
  'solo12-floating',
];

export interface Example {
  readonly id: string;
  readonly label: string;
  readonly doc: Record<string, unknown>;
}

export const EXAMPLES: readonly Example[] = Object.entries(files)
  .map(([path, doc]) => {
    const id = path.replace(/^.*\//, '').replace(/\.json$/, '');
    return { id, label: typeof doc.name === 'string' && doc.name ? doc.name : id, doc };
  })
  .sort((a, b) => (ORDER.indexOf(a.id) + 1 || 99) - (ORDER.indexOf(b.id) + 1 || 99));

export const DEFAULT_EXAMPLE = EXAMPLES.find((e) => e.id === 'stanford-1988') ?? EXAMPLES[0]!;

// @ts-check
import js from '@eslint/js';
import tseslint from 'typescript-eslint';
import globals from 'globals';

/**
 * The two restrictions every core folder has (each folder's block below adds its own: a
 * block's no-restricted-imports replaces an earlier one's for the same files).
 */
const OUTER_LAYERS = {
  group: ['**/ui/**', '**/view3d/**', '**/worker/**', '**/cli/**'],
  message: 'The core may not import outer layers.',
};
const PRESENTATION = {
  group: ['three', 'katex'],
  message: 'The core may not import presentation libraries.',
};

export default tseslint.config(
  { ignores: ['dist', 'lib', 'node_modules', 'coverage'] },
  js.configs.recommended,
  ...tseslint.configs.recommended,
  {
    languageOptions: { globals: { ...globals.node, ...globals.browser } },
    rules: {
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_' }],
      'no-new-func': 'error',
      'no-eval': 'error',
    },
  },
  {
    // The pure core: no DOM, no UI layers, no third-party adapters other than its own.
    files: [
      'src/cas/**',
      'src/dynamics/**',
      'src/numeric/**',
      'src/robot/**',
      'src/codegen/**',
      'src/identification/**',
      'src/urdf/**',
    ],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [OUTER_LAYERS, PRESENTATION],
        },
      ],
    },
  },
  {
    // The bottom layer (issue 21): scalars, vectors, inertias over any field. It imports
    // nothing else of dynagen (and no library), so every algorithm can stand on it.
    files: ['src/spatial/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              group: ['../**', '!./**'],
              message: 'src/spatial is the bottom layer: it imports only its own modules.',
            },
            {
              group: ['three', 'katex', 'mathjs', 'nerdamer'],
              message: 'src/spatial is the bottom layer: no libraries.',
            },
          ],
        },
      ],
    },
  },
  {
    // The robot format (parsing, expressions, the robot as polynomials) is upstream of
    // everything that computes with it: it may use the CAS and the spatial layer only. The
    // URDF adapters, which need numbers, live above in src/urdf.
    files: ['src/robot/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              regex: '^\\.\\./(?!cas/|spatial/|robot/)',
              message:
                'src/robot is upstream of the algorithms: it may import src/cas and src/spatial only.',
            },
            PRESENTATION,
          ],
        },
      ],
    },
  },
  {
    // Numbers (the compiled closed form, simulation, the numeric check) come before the code
    // generator and identification in the pipeline: numeric/ imports neither (issue 21; the
    // simulation's recursion is written in codegen/simulation-spec.ts).
    files: ['src/numeric/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              group: ['**/codegen/**', '**/identification/**', '**/urdf/**'],
              message: 'src/numeric comes before the code generator, identification and URDF.',
            },
            OUTER_LAYERS,
            PRESENTATION,
          ],
        },
      ],
    },
  },
  {
    // The code generator works for any robot: it takes the base parameters as data and does
    // not import identification (identification/base-code.ts joins the two; issue 21).
    files: ['src/codegen/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              group: ['**/identification/**', '**/urdf/**'],
              message: 'src/codegen does not depend on identification or URDF.',
            },
            OUTER_LAYERS,
            PRESENTATION,
          ],
        },
      ],
    },
  },
  {
    // The robot as a model (issue 21): the parsed robot's scalars over any field, the parent
    // array, and the joint models, the one place the conventions live. It stands on the
    // spatial layer and the robot format only.
    files: ['src/model/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              regex: '^\\.\\./(?!spatial/|robot/)',
              message: 'src/model stands on src/spatial and src/robot alone.',
            },
            {
              group: ['three', 'katex', 'mathjs', 'nerdamer'],
              message: 'src/model uses no libraries.',
            },
          ],
        },
      ],
    },
  },
  {
    // The algorithms, each written once over any field (issue 21): on the spatial layer and
    // the model only, so that doubles, DAG nodes and polynomials all run them.
    files: ['src/algorithms/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              regex: '^\\.\\./(?!spatial/|model/)',
              message:
                'src/algorithms stands on src/spatial and src/model alone (scalars come in as a Field).',
            },
            {
              group: ['three', 'katex', 'mathjs', 'nerdamer'],
              message: 'src/algorithms uses no libraries.',
            },
          ],
        },
      ],
    },
  },
  {
    // The drawing layer (three.js scene, plots, kinematics for drawing) sits under the page.
    files: ['src/view3d/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              group: ['**/ui/**', '**/cli/**', '**/worker/**'],
              message: 'view3d draws; panels and controls live in src/ui.',
            },
          ],
        },
      ],
    },
  },
  {
    // Workers and the command line use the core, never the page.
    files: ['src/worker/**', 'src/cli/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            {
              group: ['**/ui/**', '**/view3d/**'],
              message: 'Workers and the command line may not import the page.',
            },
          ],
        },
      ],
    },
  },
);

// The bundled examples of the menu: documents of examples/, as their text (esbuild's text
// loader), the paper's first.
import paper from '../../examples/paper.json';
import paperXml from '../../examples/paper.xml';
import paperCheck from '../../examples/paper_check_fails.json';
import execExplain from '../../examples/exec_explain.json';
import execFallbackEffects from '../../examples/exec_fallback_effects.json';
import door from '../../examples/door.json';
import doorAssume from '../../examples/door_assume.json';
import pickAndPlace from '../../examples/pick_and_place.json';
import plansDeadBranch from '../../examples/plans_dead_branch.json';
import execParallel from '../../examples/exec_parallel_subtrees.json';
import execRetry from '../../examples/exec_retry.json';
import nav2 from '../../examples/nav2_navigate.xml';
import outcomesNav2 from '../../examples/exec_outcomes_nav2.json';
import typo from '../../examples/typo.json';

export const EXAMPLES = [
  { name: 'paper.json — the paper’s example', text: paper },
  { name: 'paper.xml — the same in BT.CPP XML', text: paperXml },
  { name: 'paper_check_fails.json — a state outside R', text: paperCheck },
  { name: 'exec_explain.json — runs of the tick', text: execExplain },
  { name: 'exec_fallback_effects.json — plans vs execution', text: execFallbackEffects },
  { name: 'door.json — an unused action', text: door },
  { name: 'door_assume.json — domain assumptions', text: doorAssume },
  { name: 'pick_and_place.json', text: pickAndPlace },
  { name: 'plans_dead_branch.json — dead nodes', text: plansDeadBranch },
  { name: 'exec_parallel_subtrees.json — parallel', text: execParallel },
  { name: 'exec_retry.json — decorators', text: execRetry },
  { name: 'nav2_navigate.xml — a Nav2 tree', text: nav2 },
  { name: 'exec_outcomes_nav2.json — actions that fail', text: outcomesNav2 },
  { name: 'typo.json — a typo the warnings catch', text: typo },
];

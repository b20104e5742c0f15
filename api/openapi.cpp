#include "api/openapi.hpp"

#include <nlohmann/json.hpp>

#include "api/option_table.hpp"
#include "api/version.hpp"

namespace cbt::api {
namespace {

constexpr const char* kSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "CBT document",
  "type": "object",
  "oneOf": [{"required": ["tree"], "not": {"required": ["btcpp_xml"]}}, {"required": ["btcpp_xml"], "not": {"required": ["tree"]}}],
  "additionalProperties": false,
  "properties": {
    "conditions": {"type": "array", "items": {"$ref": "#/$defs/name"}},
    "actions": {"type": "object", "propertyNames": {"$ref": "#/$defs/name"},
      "additionalProperties": {"type": "object", "additionalProperties": false,
        "properties": {"pre": {"$ref": "#/$defs/literals"}, "post": {"$ref": "#/$defs/literals"},
          "may_fail": {"type": "boolean", "description": "execution semantics, outcomes robust or possible: a tick whose pre holds may also fail, applying post_fail"},
          "post_fail": {"$ref": "#/$defs/literals", "description": "what a failure of a may_fail action whose pre held writes (an error code)"}}}},
    "tree": {"$ref": "#/$defs/node"},
    "goal": {"$ref": "#/$defs/literals"},
    "initial_state": {"type": "object", "propertyNames": {"$ref": "#/$defs/name"}, "additionalProperties": {"type": "boolean"},
      "description": "a partial state to check against R (execution semantics): the answer's check"},
    "assume": {"type": "array", "items": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/literal"}},
      "description": "domain assumptions as clauses (CNF): states violating one are don't-cares of the answer"},
    "btcpp_xml": {"type": "string", "description": "the tree as BehaviorTree.CPP v3/v4 XML instead of \"tree\" (README.md, \"From BehaviorTree.CPP\"); the fields beside it win over its <TreeNodesModel>"},
    "node_kinds": {"type": "object", "description": "with btcpp_xml: custom node ID -> kind (sequence, fallback, pass, inverter, force_success, force_failure, if_then_else, reactive_sequence, reactive_fallback, sequence_with_memory, while_do_else, recovery, pipeline_sequence, round_robin) or {\"condition\": literal}",
      "additionalProperties": {"oneOf": [{"type": "string"}, {"type": "object", "required": ["condition"], "properties": {"condition": {"$ref": "#/$defs/literal"}}, "additionalProperties": false}]}},
    "btcpp_includes": {"type": "object", "additionalProperties": {"type": "string"},
      "description": "with btcpp_xml: the text of each file an <include path> names, by that path (the service reads no files)"},
    "main_tree": {"type": "string", "minLength": 1, "description": "with btcpp_xml: the ID of the <BehaviorTree> to read, as createTree(ID) picks it; wins over main_tree_to_execute"},
    "options": "from option_specs()"
  },
  "$defs": {
    "name": {"type": "string", "pattern": "^[A-Za-z_][A-Za-z0-9_]*$", "not": {"enum": ["true", "false"]}},
    "literal": {"type": "string", "pattern": "^!?[A-Za-z_][A-Za-z0-9_]*$"},
    "literals": {"type": "array", "items": {"$ref": "#/$defs/literal"}},
    "node": {"type": "object", "required": ["type"], "properties": {"name": {"type": "string"}},
      "oneOf": [
        {"properties": {"type": {"const": "action"}, "name": true, "action": {"$ref": "#/$defs/name"}},
         "required": ["action"], "additionalProperties": false},
        {"properties": {"type": {"const": "condition"}, "name": true, "condition": {"$ref": "#/$defs/literal"}},
         "required": ["condition"], "additionalProperties": false},
        {"properties": {"type": {"enum": ["sequence", "fallback", "reactive_sequence", "reactive_fallback",
             "sequence_with_memory", "pipeline_sequence"]}, "name": true,
           "children": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/node"}}},
         "required": ["children"], "additionalProperties": false,
         "description": "the sequence and fallback families (BehaviorTree.CPP's, and Nav2's PipelineSequence); the plans semantics reads each as sequence or fallback"},
        {"properties": {"type": {"const": "recovery"}, "name": true,
           "children": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"$ref": "#/$defs/node"}},
           "number_of_retries": {"type": "integer", "minimum": 0, "maximum": 2147483647, "description": "default 1"}},
         "required": ["children"], "additionalProperties": false,
         "description": "Nav2's RecoveryNode: the first child; on its failure the second, then the first again, at most number_of_retries times; execution semantics only"},
        {"properties": {"type": {"const": "round_robin"}, "name": true,
           "children": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/node"}},
           "wrap_around": {"type": "boolean", "description": "default false: Failure once the last child has returned"}},
         "required": ["children"], "additionalProperties": false,
         "description": "Nav2's RoundRobin: from the child after the last one that returned, Success at the first success; execution semantics only"},
        {"properties": {"type": {"const": "parallel"}, "name": true,
           "children": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/node"}},
           "success_threshold": {"type": "integer", "minimum": 1,
             "description": "children that must succeed (default: all; execution semantics only unless all)"},
           "failure_threshold": {"type": "integer", "minimum": 1,
             "description": "failures that end the parallel (default: as soon as success is out of reach; execution semantics only)"}},
         "required": ["children"], "additionalProperties": false},
        {"properties": {"type": {"const": "parallel_all"}, "name": true,
           "children": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/node"}},
           "max_failures": {"type": "integer", "minimum": 1, "description": "failures at which it fails (default 1)"}},
         "required": ["children"], "additionalProperties": false,
         "description": "every child ticked in order; Success iff fewer than max_failures failed (BehaviorTree.CPP's ParallelAll); execution semantics only"},
        {"properties": {"type": {"enum": ["if_then_else", "while_do_else"]}, "name": true,
           "children": {"type": "array", "minItems": 2, "maxItems": 3, "items": {"$ref": "#/$defs/node"}}},
         "required": ["children"], "additionalProperties": false,
         "description": "if the first child succeeds, the second's result, else the third's (Failure without one); execution semantics only"},
        {"properties": {"type": {"enum": ["always_success", "always_failure"]}, "name": true},
         "additionalProperties": false,
         "description": "a leaf that changes nothing and returns that status (execution semantics only)"},
        {"properties": {"type": {"enum": ["inverter", "force_success", "force_failure"]}, "name": true,
           "child": {"$ref": "#/$defs/node"}},
         "required": ["child"], "additionalProperties": false,
         "description": "a decorator (execution semantics only)"},
        {"properties": {"type": {"enum": ["repeat", "retry"]}, "name": true, "child": {"$ref": "#/$defs/node"},
           "count": {"type": "integer", "minimum": 1, "description": "most ticks of the child"}},
         "required": ["child", "count"], "additionalProperties": false,
         "description": "repeat: until a failure, retry: until a success, at most count ticks (execution semantics only)"}]}
  }
})json";

constexpr const char* kOpenApi = R"json({
  "openapi": "3.1.0",
  "info": {"title": "cbtreq", "version": "VERSION",
    "description": "Initial requirements of Conditioned Behavior Trees. Every error is an RFC 9457 problem document (application/problem+json) with a JSON Pointer per error."},
  "paths": {
    "/requirements": {"post": {"summary": "Compute the initial requirements R of a CBT",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Cbt"}}}},
      "responses": {
        "200": {"description": "R as a formula and an irredundant prime DNF; under \"semantics\": \"compare\" both answers and their differences", "content": {"application/json": {"schema": {"oneOf": [{"$ref": "#/components/schemas/Requirements"}, {"$ref": "#/components/schemas/Comparison"}]}}}},
        "400": {"$ref": "#/components/responses/Problem"}, "408": {"$ref": "#/components/responses/Problem"}, "411": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "417": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"},
        "431": {"$ref": "#/components/responses/Problem"}, "503": {"$ref": "#/components/responses/Problem"}, "504": {"$ref": "#/components/responses/Problem"}}}},
    "/check": {"post": {"summary": "Check the document's initial_state against R (execution semantics), from the runs of the tick from it where they are few, without computing R",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Cbt"}}}},
      "responses": {
        "200": {"description": "The check, as /requirements gives it beside R", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/StandaloneCheck"}}}},
        "400": {"$ref": "#/components/responses/Problem"}, "408": {"$ref": "#/components/responses/Problem"}, "411": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "417": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"},
        "431": {"$ref": "#/components/responses/Problem"}, "501": {"$ref": "#/components/responses/Problem"}, "503": {"$ref": "#/components/responses/Problem"}, "504": {"$ref": "#/components/responses/Problem"}}}},
    "/validate": {"post": {"summary": "Parse and model-check a CBT only",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Cbt"}}}},
      "responses": {
        "200": {"description": "The document is valid", "content": {"application/json": {"schema": {"type": "object",
          "properties": {"valid": {"const": true}, "conditions": {"type": "array", "items": {"type": "string"}},
            "actions": {"type": "array", "items": {"type": "string"}}, "horizon": {"type": "integer"}, "nodes": {"type": "integer"},
            "semantics": {"enum": ["plans", "execution", "compare"]},
            "outcomes": {"enum": ["nominal", "robust", "possible"], "description": "the outcomes a solve of the document would cover"},
            "tree": {"$ref": "#/components/schemas/DrawnNode"}, "warnings": {"$ref": "#/components/schemas/Warnings"}}}}}},
        "400": {"$ref": "#/components/responses/Problem"}, "408": {"$ref": "#/components/responses/Problem"}, "411": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "417": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"},
        "431": {"$ref": "#/components/responses/Problem"}, "503": {"$ref": "#/components/responses/Problem"}}}},
    "/encode": {"post": {"summary": "The encoding of a CBT as SMT-LIB2: the paper's form, or the tick circuit under the execution semantics",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Cbt"}}}},
      "responses": {
        "200": {"description": "SMT-LIB2 script", "content": {"text/plain": {"schema": {"type": "string"}}}},
        "400": {"$ref": "#/components/responses/Problem"}, "408": {"$ref": "#/components/responses/Problem"}, "411": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "417": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"},
        "431": {"$ref": "#/components/responses/Problem"}, "503": {"$ref": "#/components/responses/Problem"}, "504": {"$ref": "#/components/responses/Problem"}}}},
    "/export": {"post": {"summary": "The document as BehaviorTree.CPP v4 XML (what `cbtreq export` prints): a JSON CBT written as XML with its model in <TreeNodesModel>; an XML file as it is, with the model that lived beside it written in. With format=json, the JSON document it stands for (an XML file's subtrees expanded in place; its lines and ports left behind)",
      "parameters": [
        {"name": "format", "in": "query", "required": false, "schema": {"enum": ["btcpp", "json"], "default": "btcpp"}, "description": "the output's format: BehaviorTree.CPP v4 XML, or the JSON document, two-space indented, which reads back to the same model, options, initial_state and warnings"},
        {"name": "main_tree", "in": "query", "required": false, "schema": {"type": "string"}, "description": "XML bodies only: the <BehaviorTree> to read (main_tree)"}],
      "requestBody": {"required": true, "content": {
        "application/json": {"schema": {"$ref": "#/components/schemas/Cbt"}},
        "application/xml": {"schema": {"type": "string", "description": "a BehaviorTree.CPP v3/v4 XML file"}}}},
      "responses": {
        "200": {"description": "BehaviorTree.CPP v4 XML that cbtreq reads back to the same model, or (format=json) the JSON document", "content": {"application/xml": {"schema": {"type": "string"}}, "application/json": {"schema": {"$ref": "#/components/schemas/Cbt"}}}},
        "400": {"$ref": "#/components/responses/Problem"}, "408": {"$ref": "#/components/responses/Problem"}, "411": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "417": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"},
        "431": {"$ref": "#/components/responses/Problem"}, "503": {"$ref": "#/components/responses/Problem"}}}},
    "/model": {"post": {"summary": "The <TreeNodesModel> skeleton of a BehaviorTree.CPP file: an entry for every node ID its trees use that has no model yet (docs/btcpp.md, \"From your tree to an answer\")",
      "requestBody": {"required": true, "content": {
        "application/xml": {"schema": {"type": "string", "description": "a BehaviorTree.CPP v3/v4 XML file"}},
        "application/json": {"schema": {"type": "object", "required": ["btcpp_xml"], "properties": {
          "btcpp_xml": {"type": "string"}, "btcpp_includes": {"type": "object", "additionalProperties": {"type": "string"}},
          "btcpp_model": {"type": "string", "description": "a model file to extend: kept as it is, the new entries added at the end of its last <TreeNodesModel>"}}}}}},
      "responses": {
        "200": {"description": "The model file, BehaviorTree.CPP XML", "content": {"application/xml": {"schema": {"type": "string"}}}},
        "400": {"$ref": "#/components/responses/Problem"}, "408": {"$ref": "#/components/responses/Problem"}, "411": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "417": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"},
        "431": {"$ref": "#/components/responses/Problem"}, "503": {"$ref": "#/components/responses/Problem"}}}},
    "/livez": {"get": {"summary": "Liveness", "responses": {"200": {"description": "The process serves HTTP"}}}},
    "/readyz": {"get": {"summary": "Readiness", "responses": {"200": {"description": "Ready for work"}, "503": {"$ref": "#/components/responses/Problem"}}}},
    "/healthz": {"get": {"summary": "Alias of /readyz", "responses": {"200": {"description": "Ready for work"}, "503": {"$ref": "#/components/responses/Problem"}}}},
    "/version": {"get": {"summary": "cbtreq version, git commit, Z3 version", "responses": {"200": {"description": "Versions",
      "content": {"application/json": {"schema": {"type": "object", "properties": {"version": {"type": "string"}, "commit": {"type": "string"}, "z3": {"type": "string"}}}}}}}}},
    "/metrics": {"get": {"summary": "Prometheus metrics (text format 0.0.4)", "responses": {"200": {"description": "Metrics", "content": {"text/plain": {"schema": {"type": "string"}}}}}}},
    "/openapi.json": {"get": {"summary": "This document", "responses": {"200": {"description": "OpenAPI 3.1", "content": {"application/json": {"schema": {"type": "object"}}}}}}},
    "/": {"get": {"summary": "The playground page (or, in a build without Node.js, a page saying how to build it); gzip-compressed when accepted",
      "responses": {"200": {"description": "HTML", "content": {"text/html": {"schema": {"type": "string"}}}}}}},
    "/app.js": {"get": {"summary": "The playground's script", "responses": {"200": {"description": "JavaScript", "content": {"text/javascript": {"schema": {"type": "string"}}}},
      "404": {"$ref": "#/components/responses/Problem"}}}},
    "/app.css": {"get": {"summary": "The playground's style sheet", "responses": {"200": {"description": "CSS", "content": {"text/css": {"schema": {"type": "string"}}}},
      "404": {"$ref": "#/components/responses/Problem"}}}}
  },
  "components": {
    "responses": {"Problem": {"description": "RFC 9457 problem document", "headers": {"X-Request-Id": {"schema": {"type": "string"}}},
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}}},
    "schemas": {
      "DrawnNode": {"type": "object", "description": "A node of the tree as the playground draws it", "required": ["pointer", "type"],
        "properties": {"pointer": {"type": "string"}, "line": {"type": "integer", "description": "its XML element's line (XML input)"}, "file": {"type": "string", "description": "the included file that line is in (absent: the body)"},
          "copy": {"type": "integer", "minimum": 1, "description": "XML input, a node of a subtree used more than once: which copy (from 1, in the tree's preorder)"}, "copies": {"type": "integer", "description": "how many copies of its element the tree has"}, "name": {"type": "string"}, "type": {"type": "string"}, "action": {"type": "string"},
          "pre": {"type": "array", "items": {"type": "string"}}, "post": {"type": "array", "items": {"type": "string"}},
          "may_fail": {"const": true}, "post_fail": {"type": "array", "items": {"type": "string"}},
          "condition": {"type": "string"}, "count": {"type": "integer"}, "number_of_retries": {"type": "integer"},
          "wrap_around": {"type": "boolean"}, "success_threshold": {"type": "integer"},
          "failure_threshold": {"type": "integer"}, "max_failures": {"type": "integer"},
          "subtree": {"type": "string", "description": "XML input: this node is the root of a <SubTree>'s tree, of this ID"},
          "children": {"type": "array", "items": {"$ref": "#/components/schemas/DrawnNode"}}}},
      "Cbt": "CBT_SCHEMA",
      "Requirements": {"type": "object", "required": ["requirements", "conditions", "horizon", "engine", "semantics", "stats"],
        "properties": {
          "requirements": {"$ref": "#/components/schemas/RequirementSet"},
          "conditions": {"type": "array", "items": {"type": "string"}}, "horizon": {"type": "integer"},
          "engine": {"enum": ["allsat", "qe"]}, "semantics": {"enum": ["plans", "execution"]},
          "outcomes": {"enum": ["robust", "possible"], "description": "present when options.outcomes is not nominal: the outcomes R covers"},
          "fragile": {"description": "outcomes robust: the states of nominal R outside R, and for each cube a run under a combination of outcomes that fails from states of it",
            "allOf": [{"$ref": "#/components/schemas/RequirementSet"}, {"type": "object", "properties": {
              "schedules": {"type": "array", "items": {"$ref": "#/components/schemas/Run"}},
              "schedules_left_out": {"type": "integer", "description": "cubes past max_witnesses, without a schedule"}}}]},
          "max_failures": {"oneOf": [{"type": "integer", "minimum": 0}, {"const": "unbounded"}], "description": "with outcomes: the bound R was computed under"},
          "k_profile": {"type": "object", "description": "with options.failure_profile: robust R's allowed states for max_failures 0, 1, ... until R is the unbounded one (settled) or k = 8",
            "required": ["steps", "unbounded", "settled"], "properties": {
              "steps": {"type": "array", "items": {"type": "object", "required": ["max_failures", "states", "fraction"], "properties": {
                "max_failures": {"type": "integer", "minimum": 0}, "states": {"type": "number", "minimum": 0}, "fraction": {"type": "number", "minimum": 0, "maximum": 1}}}},
              "unbounded": {"type": "object", "required": ["states", "fraction"], "properties": {"states": {"type": "number", "minimum": 0}, "fraction": {"type": "number", "minimum": 0, "maximum": 1}}},
              "settled": {"type": "boolean", "description": "the last step's R is the unbounded answer (every larger k gives it too)"}}},
          "stats": {"$ref": "#/components/schemas/Stats"},
          "assume": {"$ref": "#/components/schemas/Clauses"},
          "check": {"$ref": "#/components/schemas/Check"},
          "diagnostics": {"type": "array", "description": "with options.diagnose", "items": {"type": "object", "required": ["pointer", "code", "reason"], "properties": {
            "pointer": {"type": "string"}, "name": {"type": "string"},
            "line": {"type": "integer", "description": "XML input: the line of the node's element or of the model entry"}, "file": {"type": "string", "description": "the included or model file of that line"},
            "copies": {"type": "integer", "description": "XML input: how many nodes the element stands for (a subtree used more than once); without copy, the finding holds for every one and is given once"},
            "copy": {"type": "integer", "description": "which of the copies (from 1, in the tree's preorder) the finding is about, when it is not about all of them"},
            "code": {"enum": ["unused-action", "unused-condition", "unreachable-child", "dead-node", "always-fails", "always-succeeds", "goal-unreachable", "never-returns", "round-robin-last-succeeds", "recovery-never-helps", "single-point-of-failure"]},
            "reason": {"type": "string"}}}},
          "warnings": {"$ref": "#/components/schemas/Warnings"},
          "warnings_left_out": {"type": "integer", "description": "warnings past the first 100"}}},
      "Warnings": {"type": "array", "description": "present when the document has some: what may be a mistake that changes the answer (a typo); options.strict refuses them instead",
        "items": {"type": "object", "required": ["code", "pointer", "detail"], "properties": {
          "code": {"enum": ["undeclared-condition", "similar-names"]}, "pointer": {"type": "string"}, "detail": {"type": "string"},
          "suggestion": {"type": "string", "description": "the name most likely meant"},
          "line": {"type": "integer", "description": "XML input: the line of the model entry"}, "file": {"type": "string"}}}},
      "Clauses": {"type": "array", "items": {"type": "array", "items": {"type": "string"}},
        "description": "the document's assume as read (sorted, repeats and clauses true everywhere left out); present when not empty"},
      "Check": {"type": "object", "required": ["state", "holds"], "description": "present when the document has initial_state",
        "properties": {
          "state": {"type": "object", "additionalProperties": {"type": "boolean"}},
          "holds": {"type": "boolean", "description": "every completion of the state that the assumption allows is in R"},
          "runs": {"type": "array", "items": {"$ref": "#/components/schemas/Run"}, "description": "when it holds: the runs, their states a partition of the state"},
          "more_runs": {"type": "boolean", "description": "more runs than max_witnesses"},
          "counterexample": {"type": "object", "additionalProperties": {"type": "boolean"}, "description": "when it does not hold: an allowed completion outside R"},
          "run": {"$ref": "#/components/schemas/Run"},
          "plans": {"type": "array", "description": "plans semantics, when it holds: plans whose states cover the state's", "items": {"$ref": "#/components/schemas/Plan"}},
          "more_plans": {"type": "boolean"},
          "alternatives": {"type": "array", "description": "plans semantics, when it does not hold: how each top-level alternative fails at the counterexample",
            "items": {"type": "object", "required": ["pointer"], "properties": {
              "pointer": {"type": "string"}, "name": {"type": "string"}, "explained": {"const": false},
              "false_goal": {"type": "string"},
              "fails_at": {"type": "object", "properties": {"pointer": {"type": "string"}, "name": {"type": "string"}, "type": {"type": "string"},
                "action": {"type": "string"}, "condition": {"type": "string"}, "step": {"type": "integer"}, "false_literal": {"type": "string"}}}}}},
          "why": {"type": "array", "description": "when it does not hold: why, node by node, from the root down to the deepest blockers (pre-order; a reason's causes follow it one depth deeper)",
            "items": {"type": "object", "required": ["depth", "pointer", "text"], "properties": {
              "depth": {"type": "integer", "minimum": 0}, "step": {"type": "integer", "minimum": 1, "description": "execution: the failing node's step in the run's trace, from 1"},
              "pointer": {"type": "string"}, "line": {"type": "integer"}, "file": {"type": "string"}, "name": {"type": "string"},
              "copy": {"type": "integer"}, "copies": {"type": "integer"},
              "text": {"type": "string", "description": "the reason in words naming the node: 'fallback \"enter\" (line 4) at step 2: every child failed'"}}}},
          "nearest_fixes": {"type": "array", "description": "when it does not hold: every fix of the fewest condition changes that puts the state inside R (at most max_witnesses)",
            "items": {"type": "object", "required": ["changes", "state"], "properties": {
              "changes": {"type": "array", "items": {"type": "string"}, "description": "the literals set: each flips one of the state's or fixes one it leaves free"},
              "state": {"type": "object", "additionalProperties": {"type": "boolean"}, "description": "the state with the changes"},
              "run": {"$ref": "#/components/schemas/Run"}, "plan": {"$ref": "#/components/schemas/Plan"}}}},
          "more_fixes": {"type": "boolean", "description": "fixes of that size past max_witnesses"},
          "fixes_search_stopped": {"type": "integer", "description": "the search stopped at its budget: no fix has fewer changes than this; others of this size may be missing"},
          "nearest_fixes_missing": {"type": "string", "description": "POST /check: why no fixes are given (R, which they needed, did not come)"}}},
      "Plan": {"type": "object", "required": ["states", "plan"], "properties": {
        "states": {"type": "array", "items": {"type": "string"}},
        "plan": {"type": "array", "items": {"type": "object", "properties": {"noop": {"const": true},
          "nodes": {"type": "array", "items": {"type": "object", "properties": {"pointer": {"type": "string"}, "line": {"type": "integer"}, "file": {"type": "string"}, "copy": {"type": "integer", "minimum": 1, "description": "XML input, a node of a subtree used more than once: which copy (from 1, in the tree's preorder)"}, "copies": {"type": "integer", "description": "how many copies of its element the tree has"}, "name": {"type": "string"},
            "type": {"type": "string"}, "action": {"type": "string"}, "condition": {"type": "string"}}}}}}}}},
      "StandaloneCheck": {"type": "object", "required": ["check", "conditions", "semantics", "stats"], "properties": {
        "check": {"$ref": "#/components/schemas/Check"},
        "assume": {"$ref": "#/components/schemas/Clauses"},
        "conditions": {"type": "array", "items": {"type": "string"}}, "semantics": {"const": "execution"},
        "stats": {"type": "object", "properties": {
          "method": {"enum": ["runs", "requirements"], "description": "runs: decided from the runs alone; requirements: they were too many, R was computed"},
          "time_ms": {"type": "number"}, "runs_ticked": {"type": "integer"}}}}},
      "Run": {"type": "object", "required": ["states", "result", "trace"], "properties": {
        "states": {"type": "array", "items": {"type": "string"}},
        "result": {"enum": ["success", "failure", "never_returns"], "description": "never_returns: the root returns RUNNING forever (BehaviorTree.CPP's tickWhileRunning() would not return)"},
        "false_goal": {"type": "string"},
        "failures": {"type": "array", "description": "a run under a combination of outcomes with failures: the ticks that failed by their outcome, in order",
          "items": {"type": "object", "required": ["step", "pointer", "action"], "properties": {"step": {"type": "integer", "minimum": 1, "description": "into trace, from 1"},
            "pointer": {"type": "string"}, "line": {"type": "integer"}, "file": {"type": "string"}, "name": {"type": "string"}, "action": {"type": "string"}}}},
        "trace": {"type": "array", "items": {"type": "object", "required": ["pointer", "type", "status"], "properties": {
          "pointer": {"type": "string"}, "line": {"type": "integer"}, "file": {"type": "string"}, "copy": {"type": "integer", "minimum": 1, "description": "XML input, a node of a subtree used more than once: which copy (from 1, in the tree's preorder)"}, "copies": {"type": "integer", "description": "how many copies of its element the tree has"},
          "name": {"type": "string"}, "type": {"type": "string"}, "action": {"type": "string"},
          "status": {"enum": ["success", "failure", "running"]}, "tick": {"type": "integer", "minimum": 1, "description": "the tick of the root this step belongs to (from 1), in a run whose root returned RUNNING and was ticked again"},
          "retry": {"type": "integer", "minimum": 1, "description": "below a recovery (Nav2's RecoveryNode), the nearest one's retry this step belongs to: k after the k-th failure of its first child (its second child, then the first again); absent in the first attempt"},
          "false_literal": {"type": "string"},
          "failed_by_outcome": {"const": true, "description": "a may_fail action whose pre held, failed by its outcome"}}}}}},
      "Comparison": {"type": "object", "required": ["plans", "execution", "only_plans", "only_execution", "conditions", "horizon", "engine", "semantics", "stats"],
        "properties": {
          "plans": {"$ref": "#/components/schemas/RequirementSet"}, "execution": {"$ref": "#/components/schemas/RequirementSet"},
          "only_plans": {"$ref": "#/components/schemas/Difference"}, "only_execution": {"$ref": "#/components/schemas/Difference"},
          "assume": {"$ref": "#/components/schemas/Clauses"},
          "conditions": {"type": "array", "items": {"type": "string"}},
          "horizon": {"type": "object", "properties": {"plans": {"type": "integer"}, "execution": {"type": "integer"}}},
          "engine": {"enum": ["allsat", "qe"]}, "semantics": {"const": "compare"},
          "stats": {"type": "object", "properties": {"time_ms": {"type": "number"},
            "plans": {"$ref": "#/components/schemas/Stats"}, "execution": {"$ref": "#/components/schemas/Stats"}}}}},
      "RequirementSet": {"type": "object", "properties": {"formula": {"type": "string"},
        "dnf": {"type": "array", "items": {"type": "array", "items": {"type": "string"}}},
        "circuit": {"type": "object", "description": "execution semantics, nominal outcomes: R itself when its DNF needs more than max_cubes cubes (dnf is then absent)",
          "properties": {"nodes": {"type": "array", "items": {"type": "object", "required": ["op"], "properties": {
            "op": {"enum": ["var", "true", "false", "not", "and", "or"]}, "name": {"type": "string"},
            "args": {"type": "array", "items": {"type": "integer"}, "description": "indices of earlier nodes"}}},
            "description": "a shared DAG over the conditions, the root last"},
            "smtlib": {"type": "string", "description": "the same as one SMT-LIB2 term, its inner nodes bound by let"}}},
        "dnf_complete": {"const": false, "description": "present with circuit: the DNF is not given"},
        "satisfiable": {"type": "boolean"}, "valid": {"type": "boolean"}}},
      "Difference": {"type": "object", "description": "states where one semantics promises success and the other does not",
        "properties": {"formula": {"type": "string"},
          "dnf": {"type": "array", "items": {"type": "array", "items": {"type": "string"}}},
          "example": {"type": ["object", "null"], "additionalProperties": {"type": "boolean"},
            "description": "one allowed state of the difference's first cube (conditions it need not fix false), null when empty"}}},
      "Stats": {"type": "object", "properties": {
        "method": {"enum": ["summaries", "enumeration", "elimination", "runs"]}, "time_ms": {"type": "number"},
        "solver_checks": {"type": "integer"}, "cover_checks": {"type": "integer"},
        "cubes_before_minimization": {"type": "integer"}, "cubes_after_minimization": {"type": "integer"},
        "encoding_variables": {"type": "integer"}, "encoding_assertions": {"type": "integer"},
        "summary_pairs": {"type": "integer"},
        "most_failures": {"type": "integer", "description": "with outcomes: the bound the solve used (max_failures, or less where one tick has fewer may_fail ticks or no run met more failures); below max_failures, the bound changed nothing"}}},
      "Problem": {"type": "object", "required": ["type", "title", "status", "detail"], "properties": {
        "type": {"type": "string"}, "title": {"type": "string"}, "status": {"type": "integer"}, "detail": {"type": "string"},
        "errors": {"type": "array", "items": {"type": "object", "properties": {"pointer": {"type": "string"}, "detail": {"type": "string"},
          "line": {"type": "integer", "description": "XML input: the line of the element (from 1)"}, "column": {"type": "integer"}, "element": {"type": "string"}, "file": {"type": "string", "description": "XML input: the included file the line is in (absent: the body)"}}}}}}
    }
  }
})json";

nlohmann::ordered_json schema_with_options() {
  auto j = nlohmann::ordered_json::parse(kSchema);
  j["properties"]["options"] = options_schema();
  return j;
}

}  // namespace

const std::string& cbt_schema() {
  static const std::string s = schema_with_options().dump(2) + "\n";
  return s;
}

const std::string& openapi_document() {
  static const std::string doc = [] {
    auto j = nlohmann::ordered_json::parse(kOpenApi);
    j["info"]["version"] = version();
    j["components"]["schemas"]["Cbt"] = schema_with_options();
    j["components"]["schemas"]["Cbt"].erase("$schema");
    // Every POST route takes BehaviorTree.CPP XML too, and the options as query parameters.
    const nlohmann::ordered_json options = options_schema()["properties"];
    for (const char* path : {"/requirements", "/check", "/validate", "/encode"}) {
      nlohmann::ordered_json& post = j["paths"][path]["post"];
      post["requestBody"]["content"]["application/xml"] = {
          {"schema",
           {{"type", "string"},
            {"description", "a BehaviorTree.CPP v3/v4 XML file: the document {\"btcpp_xml\": body}"}}}};
      post["parameters"] = nlohmann::ordered_json::array();
      for (const auto& [name, schema] : options.items())
        post["parameters"].push_back({{"name", name},
                                      {"in", "query"},
                                      {"required", false},
                                      {"schema", schema},
                                      {"description", "overrides the document's options." + name}});
      post["parameters"].push_back({{"name", "main_tree"},
                                    {"in", "query"},
                                    {"required", false},
                                    {"schema", {{"type", "string"}}},
                                    {"description", "XML bodies only: the <BehaviorTree> to read (main_tree)"}});
    }
    return j.dump(2) + "\n";
  }();
  return doc;
}

}  // namespace cbt::api

:- module(hestia, []).

/** <module> Hestia's knowledge base: every rule module

Loaded by the C++ engine at start-up, into module `user`, so that goals
given at the console or by `hestia query` see the exports of every
module. Loading it in plain swipl works too, but routing needs the
foreign predicates that only the hestia binary registers.
*/

:- user:use_module(house).
:- user:use_module(topology).
:- user:use_module(actions).
:- user:use_module(doors).
:- user:use_module(routing).
:- user:use_module(thesis).
:- user:use_module(hazards).
:- user:use_module(people).
:- user:use_module(objects).
:- user:use_module(waypoints).
:- user:use_module(zone).
:- user:use_module(tasks).
:- user:use_module(task_script).
:- user:use_module(house_check).
:- user:use_module(house_tests).
:- user:use_module(facts).
:- user:use_module(host).
:- user:use_module(limited_call).
:- user:use_module(robot_state).
:- user:use_module(api).

% halt/0,1 in any goal would exit the host process. The C++ engine sets
% this flag only when it is really shutting down.
:- dynamic user:hestia_halt_allowed/0.
:- at_halt(( user:hestia_halt_allowed -> true ; cancel_halt(hestia) )).

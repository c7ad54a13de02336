:- module(testing,
          [ thesis_house/0,
            load_test_house/1,          % +Text
            reset_doors/0
          ]).
:- use_module(library(error)).
:- use_module(library(readutil)).

/** <module> Helpers for the rule modules' plunit tests

Not a rule module: it lives with the tests (tests/kb/prolog), and the
plunit runner (tests/kb/plunit_runner.cpp) finds it through the search
path alias `hestia_tests`, with the rule modules already loaded into
module user, whose exports (facts:load_house/2,
robot_state:clear_robot_state/0, ...) this module sees. Used as
setup/cleanup options of `begin_tests/2` in the `.plt` files:

```
:- use_module(hestia_tests(testing)).
:- begin_tests(routing, [setup(thesis_house), cleanup(reset_doors)]).
```
*/

%!  thesis_house is det.
%
%   Load the bundled thesis house (flag hestia_default_house, set by the
%   test runner) and forget all robot-set state (robot_state.pl).
%
%   @error domain_error(valid_house, Diagnostics) if the house has errors.

thesis_house :-
    current_prolog_flag(hestia_default_house, File),
    load_checked([File]).

%!  load_test_house(+Text) is det.
%
%   Write Text (facts) to a temporary file and load it as the house, with
%   all robot-set state cleared. Throws if the facts have errors, with
%   the diagnostics, so that a typo in a test shows at once.
%
%   @error domain_error(valid_house, Diagnostics) if the facts have errors.

load_test_house(Text) :-
    must_be(text, Text),
    setup_call_cleanup(
        tmp_file_stream(text, File, Out),
        write(Out, Text),
        close(Out)),
    call_cleanup(load_checked([File]), delete_file(File)).

% Robot-set state is cleared first: an enrolled person's house:person/2
% belongs to the house it was enrolled in (as KnowledgeBase does it).
load_checked(Files) :-
    clear_robot_state,
    load_house(Files, Diags),
    (   memberchk(diagnostic(_,_,_,error,_,_), Diags)
    ->  throw(error(domain_error(valid_house, Diags), _))
    ;   true
    ).

%!  reset_doors is det.
%
%   Forget every door state the robot set; doors are as the facts say.

reset_doors :-
    clear_doors_state.

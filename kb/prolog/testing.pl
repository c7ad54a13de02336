:- module(hestia_testing,
          [ thesis_house/0,
            load_test_house/1,          % +Text
            reset_doors/0
          ]).
:- use_module(library(error)).
:- use_module(library(readutil)).
:- use_module(facts).

/** <module> Helpers for the rule modules' plunit tests

Used as setup/cleanup options of `begin_tests/2` in the `.plt` files:

```
:- begin_tests(routing, [setup(thesis_house), cleanup(reset_doors)]).
```
*/

%!  thesis_house is det.
%
%   Load the bundled thesis house (flag hestia_default_house, set by the
%   test runner) and forget every robot-set door state.
%
%   @error existence_error(file, F) if the house cannot be loaded.

thesis_house :-
    current_prolog_flag(hestia_default_house, File),
    load_checked([File]),
    reset_doors.

%!  load_test_house(+Text) is det.
%
%   Write Text (facts) to a temporary file and load it as the house, with
%   door states reset. Throws if the facts have errors, with the
%   diagnostics, so that a typo in a test shows at once.

load_test_house(Text) :-
    setup_call_cleanup(
        tmp_file_stream(text, File, Out),
        write(Out, Text),
        close(Out)),
    call_cleanup(load_checked([File]), delete_file(File)),
    reset_doors.

load_checked(Files) :-
    load_house(Files, Diags),
    (   memberchk(diagnostic(_,_,_,error,_,_), Diags)
    ->  throw(error(domain_error(valid_house, Diags), _))
    ;   true
    ).

%!  reset_doors is det.
%
%   Forget every door state the robot set; doors are as the facts say.

reset_doors :-
    retractall(doors:state(_, _)),
    retractall(doors:state_since(_, _, _)).

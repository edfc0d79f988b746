; Pick-and-place in the style of docs/semantics.md 5.1 (scenario "1to1"), used by the model tests.
(define (domain pickplace)
  (:requirements :typing :probabilistic-effects :conditional-effects :negative-preconditions
                 :universal-preconditions :disjunctive-preconditions :equality)
  (:types agent - object
          robot human - agent
          obj loc - object)
  (:predicates (at ?o - obj ?l - loc)
               (holding ?a - agent ?o - obj)
               (agent-at ?a - agent ?l - loc)
               (free ?a - agent)
               (placement ?l - loc)
               (term ?l - loc))
  (:action move
    :agent ?r - robot
    :parameters (?from ?to - loc)
    :precondition (and (agent-at ?r ?from) (not (term ?from)))
    :effect (and (not (agent-at ?r ?from)) (agent-at ?r ?to)))
  (:action stay
    :agent ?r - robot
    :parameters (?l - loc)
    :precondition (and (agent-at ?r ?l) (term ?l))
    :effect (and))
  (:action hstay
    :agent ?h - human
    :parameters (?l - loc)
    :precondition (and (agent-at ?h ?l) (term ?l))
    :effect (and))
  (:action grasp
    :agent ?r - robot
    :parameters (?o - obj ?l - loc)
    :precondition (and (agent-at ?r ?l) (at ?o ?l) (free ?r) (placement ?l))
    :effect (probabilistic 0.9 (and (not (at ?o ?l)) (holding ?r ?o) (not (free ?r)))))
  (:action place
    :agent ?r - robot
    :parameters (?o - obj ?l - loc)
    :precondition (and (agent-at ?r ?l) (holding ?r ?o) (placement ?l))
    :effect (and (at ?o ?l) (not (holding ?r ?o)) (free ?r)))
  (:action hplace
    :agent ?h - human
    :parameters (?o - obj ?l - loc)
    :precondition (and (agent-at ?h ?l) (holding ?h ?o) (placement ?l))
    :effect (and (at ?o ?l) (not (holding ?h ?o)) (free ?h)))
  (:action hmove
    :agent ?h - human
    :parameters (?from ?to - loc)
    :precondition (and (agent-at ?h ?from) (not (term ?from))
                       (or (not (term ?to)) (free ?h)))
    :effect (and (not (agent-at ?h ?from)) (agent-at ?h ?to)))
  (:action hgrasp
    :agent ?h - human
    :parameters (?o - obj ?l - loc)
    :precondition (and (agent-at ?h ?l) (at ?o ?l) (free ?h) (placement ?l))
    :effect (and (not (at ?o ?l)) (holding ?h ?o) (not (free ?h)))))

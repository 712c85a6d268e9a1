//! The interface of a backend: how to spell a constant, an input, a temporary, an operation, a
//! call and the store of the result. [`print()`] walks a [`Schedule`] through it, so that no
//! printer redoes the live sweep, the numbering, the use of arguments or the counting.

use super::schedule::{Call, Instruction, Operand, Operation, Schedule, Value};
use super::Real;

/// Where an operand is written: as an operand of an infix operator (negative constants need
/// parentheses in Rust and C) or on its own (a call argument, a list element, a result).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Position {
    /// An operand of `+ - * /` or of a negation.
    Operand,
    /// A call argument, an element of a literal, a stored value.
    Alone,
}

/// A backend's spelling of a schedule.
pub trait Printer {
    /// The spelling of an operand (text or tokens).
    type Code;

    /// A constant, already in the precision of the code.
    fn constant(&self, value: Real, position: Position) -> Self::Code;

    /// Element `index` of the argument at position `arg` of the function.
    fn input(&self, arg: usize, index: u16) -> Self::Code;

    /// The temporary of step `temp`.
    fn temp(&self, temp: usize) -> Self::Code;

    /// Step `temp`: `t{temp} = operation(operands)`.
    fn operation(&mut self, temp: usize, operation: Operation, operands: Vec<Self::Code>);

    /// Step `temp`: `t{temp} = call(operands)`.
    fn call(&mut self, temp: usize, call: Call, operands: Vec<Self::Code>);

    /// The result, after every step (leaves spelled through [`Printer::operand`] or in the
    /// backend's own way: the lanes printer reads one lane of each).
    fn store(&mut self, value: &Value);

    /// An operand, through [`Printer::constant`], [`Printer::input`] or [`Printer::temp`].
    fn operand(&self, operand: &Operand, position: Position) -> Self::Code {
        match *operand {
            Operand::Temp(t) => self.temp(t),
            Operand::Input { arg, index } => self.input(arg, index),
            Operand::Const(value) => self.constant(value, position),
        }
    }
}

/// Walks `schedule` through `printer`: every step in order, then the store of the result.
pub fn print<P: Printer>(schedule: &Schedule<'_>, printer: &mut P) {
    for step in schedule.steps() {
        match &step.instruction {
            Instruction::Operation(operation, operands) => {
                let codes = operands
                    .iter()
                    .map(|o| printer.operand(o, Position::Operand))
                    .collect();
                printer.operation(step.temp, *operation, codes);
            }
            Instruction::Call(call, operands) => {
                let codes = operands
                    .iter()
                    .map(|o| printer.operand(o, Position::Alone))
                    .collect();
                printer.call(step.temp, *call, codes);
            }
        }
    }
    printer.store(schedule.output());
}

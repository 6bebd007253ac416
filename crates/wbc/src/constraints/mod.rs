//! Constraints of the QP: floating-base dynamics ([`dynamics`]), rigid 6D foot contacts
//! with friction pyramid, CoP and unilateral force ([`contact`]), torque bounds and joint
//! position/velocity limits as acceleration bounds ([`bounds`]).

pub mod bounds;
pub mod contact;
pub mod dynamics;

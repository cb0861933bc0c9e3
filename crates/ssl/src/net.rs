//! UDP endpoints for the SSL streams: receivers that join a multicast group (address and
//! port reuse, so several programs can listen at once) or bind a unicast address, and
//! senders with the multicast interface, TTL and loopback set. One message per datagram.

use socket2::{Domain, Protocol, Socket, Type};
use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::time::Duration;

/// The default SSL addresses.
pub mod defaults {
    pub const VISION: &str = "224.5.23.2:10006";
    pub const SIM_VISION: &str = "224.5.23.2:10020";
    pub const REFEREE: &str = "224.5.23.1:10003";
    pub const SIM_CONTROL: u16 = 10300;
    pub const BLUE_CONTROL: u16 = 10301;
    pub const YELLOW_CONTROL: u16 = 10302;
    pub const GRSIM_COMMANDS: u16 = 20011;
}

/// Opens a socket that receives what is sent to `addr`: for a multicast group, bound to
/// the group's port on all interfaces with reuse, and joined on `interface` (any when
/// `None`); otherwise bound to `addr` itself.
pub fn receiver(addr: SocketAddr, interface: Option<Ipv4Addr>) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    socket.set_reuse_address(true)?;
    #[cfg(unix)]
    socket.set_reuse_port(true)?;
    match addr {
        SocketAddr::V4(v4) if v4.ip().is_multicast() => {
            socket.bind(
                &SocketAddr::V4(SocketAddrV4::new(Ipv4Addr::UNSPECIFIED, v4.port())).into(),
            )?;
            socket.join_multicast_v4(v4.ip(), &interface.unwrap_or(Ipv4Addr::UNSPECIFIED))?;
        }
        _ => socket.bind(&addr.into())?,
    }
    Ok(socket.into())
}

/// A socket for sending to `to`: for a multicast group, with the outgoing `interface`,
/// `ttl` and multicast loopback (so programs on this machine hear it) set.
pub fn sender(to: SocketAddr, interface: Option<Ipv4Addr>, ttl: u32) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    if let SocketAddr::V4(v4) = to {
        if v4.ip().is_multicast() {
            socket.set_multicast_ttl_v4(ttl)?;
            socket.set_multicast_loop_v4(true)?;
            if let Some(interface) = interface {
                socket.set_multicast_if_v4(&interface)?;
            }
        }
    }
    let bind = match interface {
        Some(ip) if !to.ip().is_loopback() => SocketAddr::V4(SocketAddrV4::new(ip, 0)),
        _ if to.ip().is_loopback() => SocketAddr::from(([127, 0, 0, 1], 0)),
        _ => SocketAddr::from(([0, 0, 0, 0], 0)),
    };
    socket.bind(&bind.into())?;
    Ok(socket.into())
}

/// Receives one datagram within `wait` into `buf`: its length and sender, or `None`.
pub fn receive(
    socket: &UdpSocket,
    buf: &mut [u8],
    wait: Duration,
) -> io::Result<Option<(usize, SocketAddr)>> {
    if wait.is_zero() {
        socket.set_nonblocking(true)?;
    } else {
        socket.set_nonblocking(false)?;
        socket.set_read_timeout(Some(wait))?;
    }
    match socket.recv_from(buf) {
        Ok(got) => Ok(Some(got)),
        Err(e)
            if matches!(
                e.kind(),
                io::ErrorKind::WouldBlock
                    | io::ErrorKind::TimedOut
                    | io::ErrorKind::ConnectionRefused
                    | io::ErrorKind::ConnectionReset
            ) =>
        {
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unicast_receiver_hears_a_sender() {
        let rx = receiver("127.0.0.1:0".parse().unwrap(), None).unwrap();
        let to = rx.local_addr().unwrap();
        let tx = sender(to, None, 1).unwrap();
        tx.send_to(b"ping", to).unwrap();
        let mut buf = [0u8; 16];
        let (n, _) = receive(&rx, &mut buf, Duration::from_secs(2))
            .unwrap()
            .unwrap();
        assert_eq!(&buf[..n], b"ping");
        assert!(receive(&rx, &mut buf, Duration::ZERO).unwrap().is_none());
    }
}
